#!/usr/bin/env bash
# Installs the independent checkers the tests use on our outputs:
#   .venv/         IfcOpenShell and pytest (tests/exports.rs checks every IFC with them), and
#                  numpy, laspy, dask and mypy (stubtest) for the Python package's tests (scripts/test-python.sh)
#   .tools/        the Khronos glTF validator (checks every .glb) and playwright-core
#   chromium       Debian's headless browser, for report.html (tests/report.rs)
set -euo pipefail
cd "$(dirname "$0")/.."
if [ ! -x .venv/bin/python ] || ! .venv/bin/python -c "import ifcopenshell, pytest, numpy, laspy, dask.distributed, mypy" 2>/dev/null; then
    python3 -m venv .venv
    .venv/bin/pip install --quiet --disable-pip-version-check ifcopenshell pytest numpy laspy "dask[distributed]" mypy
fi
.venv/bin/python -c "import ifcopenshell; print('IfcOpenShell', ifcopenshell.version)"
if [ ! -d .tools/node_modules/gltf-validator ]; then
    mkdir -p .tools
    (cd .tools && npm install --silent --no-audit --no-fund gltf-validator >/dev/null)
fi
echo "gltf-validator $(node -e "console.log(require('./.tools/node_modules/gltf-validator/package.json').version)")"
# Headless Chromium for tests/report.rs: Debian's package (no browser download), driven by
# playwright-core from npm.
if [ ! -x /usr/bin/chromium ]; then
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null
fi
if [ ! -d .tools/node_modules/playwright-core ]; then
    mkdir -p .tools
    (cd .tools && npm install --silent --no-audit --no-fund playwright-core >/dev/null)
fi
echo "$(/usr/bin/chromium --version 2>/dev/null), playwright-core $(node -e "console.log(require('./.tools/node_modules/playwright-core/package.json').version)")"
