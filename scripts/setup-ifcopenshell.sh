#!/usr/bin/env bash
# Creates .venv with IfcOpenShell and pytest, which tests/ifc.rs uses to check every IFC we write.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ ! -x .venv/bin/python ] || ! .venv/bin/python -c "import ifcopenshell, pytest" 2>/dev/null; then
    python3 -m venv .venv
    .venv/bin/pip install --quiet --disable-pip-version-check ifcopenshell pytest
fi
.venv/bin/python -c "import ifcopenshell; print('IfcOpenShell', ifcopenshell.version)"
