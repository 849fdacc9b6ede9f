"""Fixtures: the spacewise binary (the reference the package must match byte for byte) and
small storeys it simulates, in every format its readers take."""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]


@pytest.fixture(scope="session")
def binary() -> pathlib.Path:
    """The release binary (SPACEWISE_BIN, or built with cargo)."""
    given = os.environ.get("SPACEWISE_BIN")
    if given:
        return pathlib.Path(given)
    subprocess.run(["cargo", "build", "--release", "-q", "--bin", "spacewise"], cwd=ROOT, check=True)
    return ROOT / "target" / "release" / "spacewise"


def need(module: str):
    """The module, or the test skipped without it; under CI (the CI variable set) a missing
    module fails the test, as the Rust tests fail without their checkers."""
    if os.environ.get("CI"):
        import importlib

        return importlib.import_module(module)
    return pytest.importorskip(module)


def run(binary, *args, **kw):
    """Runs the binary; fails the test with its stderr when it fails."""
    r = subprocess.run([str(binary), *map(str, args)], capture_output=True, text=True, **kw)
    assert r.returncode == 0, f"spacewise {' '.join(map(str, args))}: {r.stderr}"
    return r.stdout


@pytest.fixture(scope="session")
def storey(binary, tmp_path_factory) -> pathlib.Path:
    """A labelled storey of about 100 000 points in every format (spacewise synth)."""
    out = tmp_path_factory.mktemp("storey")
    run(binary, "synth", "--seed", 5, "--points", 100_000, "--out", out)
    return out


def cli_reconstruct(binary, tmp_path, *args) -> pathlib.Path:
    """`spacewise reconstruct ARGS --out DIR`: the folder of model.json, model.ifc, ..."""
    out = tmp_path / "cli"
    run(binary, "reconstruct", *args, "--out", out)
    return out
