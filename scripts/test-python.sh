#!/usr/bin/env bash
# The Python package (crates/python): builds the wheel into .venv (made by
# scripts/setup-checkers.sh, with IfcOpenShell, pytest, numpy, laspy and dask) with
# `pip install ./crates/python`, as the README says, and runs its pytest suite against the
# release binary (model.json, IFC and glTF byte for byte, every reader, errors, a Dask batch).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-checkers.sh >/dev/null
cargo build --release -q --bin spacewise
.venv/bin/pip install --quiet --disable-pip-version-check --force-reinstall --no-deps ./crates/python
.venv/bin/python -c "import spacewise; print('spacewise', spacewise.__version__, 'for Python')"
SPACEWISE_BIN="$PWD/target/release/spacewise" .venv/bin/python -m pytest -q -p no:cacheprovider crates/python/tests "$@"
