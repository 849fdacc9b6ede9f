"""The type stubs match the module (mypy's stubtest), and a typed call checks."""

import pathlib
import subprocess
import sys

import pytest
from conftest import need


def test_stubs_match_the_module():
    need("mypy")
    r = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "spacewise", "--ignore-disjoint-bases"],
        capture_output=True, text=True,
    )
    assert r.returncode == 0, r.stdout + r.stderr


def test_a_wrong_call_is_caught(tmp_path):
    need("mypy")
    p = tmp_path / "use.py"
    p.write_text(
        "import numpy as np, spacewise\n"
        "m = spacewise.reconstruct(np.zeros((3, 3)), [3, 3, 1], preset='thesis')\n"
        "w: float = m.walls[0].thickness\n"
        "m.write_ifc(3.5)\n"
    )
    r = subprocess.run([sys.executable, "-m", "mypy", "--no-incremental", str(p)], capture_output=True, text=True)
    assert "use.py:4: error" in r.stdout and "Found 1 error in 1 file" in r.stdout, r.stdout
