#!/usr/bin/env bash
# The README's test command: sets up the outside checkers (IfcOpenShell, the Khronos glTF
# validator, headless Chromium: scripts/setup-checkers.sh), runs every Rust test of the
# workspace and the Python package's suite, as CI does (.ci/run calls this after fmt and
# clippy), and says after the summary which checks could not run, and why. Under CI (the `CI`
# variable set) a check that cannot run fails its test instead.
set -uo pipefail
cd "$(dirname "$0")/.."
unchecked="${CARGO_TARGET_DIR:-target}/tmp/unchecked.txt"
mkdir -p "$(dirname "$unchecked")"
rm -f "$unchecked"
failed=()
if ! bash scripts/setup-checkers.sh; then
    [ -n "${CI:-}" ] && { echo "scripts/setup-checkers.sh failed: CI must have every checker" >&2; exit 1; }
    echo "scripts/setup-checkers.sh failed: the tests go on, and say what they could not check" >&2
fi
cargo test --workspace --release "$@" || failed+=("cargo test --workspace --release")
if [ -x .venv/bin/python ]; then
    bash scripts/test-python.sh || failed+=("scripts/test-python.sh")
else
    echo "the Python package's tests: no .venv (scripts/setup-checkers.sh failed)" >>"$unchecked"
fi
echo
echo "==== spacewise tests: summary ===="
if [ ${#failed[@]} -eq 0 ]; then
    echo "all passed"
else
    printf 'FAILED: %s\n' "${failed[@]}"
fi
if [ -s "$unchecked" ]; then
    echo "NOT CHECKED (these tests passed without their outside checker):"
    sort -u "$unchecked" | sed 's/^/  - /'
else
    echo "every outside checker ran (IfcOpenShell, glTF validator, Chromium)"
fi
[ ${#failed[@]} -eq 0 ]
