#!/usr/bin/env bash
# Writes BENCHMARKS.md: runs every benchmark whose tables it holds and puts their outputs
# (the markdown that `spacewise benchmark ...` prints) together, each table under its date and
# the command that made it. Real data first.
#
# Usage: bash scripts/benchmarks.sh [--quick] [--out DIR] [--python PYTHON]
#   --quick   skip the reading-speed runs (scripts/bench-read.py, about 10 minutes) and keep
#             that section of the present BENCHMARKS.md as it is, under its own date
#   --out     where the benchmarks write their models (default target/benchmarks)
#   --python  the Python for scripts/bench-read.py (it makes a venv with pyarrow, laspy and
#             lazrs under /tmp/spacewise-bench-read when this one lacks them)
# Needs ../shared/real (and ../shared/ifc for --ifc) beside the repository.
set -euo pipefail
cd "$(dirname "$0")/.."

quick=0
out=target/benchmarks
python=python3
while [ $# -gt 0 ]; do
    case "$1" in
        --quick) quick=1 ;;
        --out) out="$2"; shift ;;
        --python) python="$2"; shift ;;
        -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
        *) echo "benchmarks.sh: unknown argument $1" >&2; exit 2 ;;
    esac
    shift
done

cargo build --release --quiet --bin spacewise
bin=target/release/spacewise
mkdir -p "$out"
doc=$(mktemp)
trap 'rm -f "$doc"' EXIT
start=$(date +%s)

now() { date -u '+%Y-%m-%d %H:%M UTC'; }
say() { printf '%s\n' "$@" >>"$doc"; }

# run NAME ARGS...: `spacewise benchmark ARGS --out $out/NAME`, its tables in $out/NAME.md;
# writes the dated command line above them.
run() {
    local name=$1
    shift
    echo "benchmarks.sh: benchmark $* ($(now))" >&2
    local t=$(date +%s)
    "$bin" benchmark "$@" --out "$out/$name" >"$out/$name.md"
    say "$(now), $(( $(date +%s) - t )) s. Command: \`spacewise benchmark${*:+ $*}\`" ""
}

# The features table's totals (its last **all** row) of a benchmark's output.
all_row() { awk '/^With /{f=1} f && /^\| \*\*all\*\*/{r=$0} END{print r}' "$1"; }

cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')
mem=$(awk '/MemTotal/{printf "%.0f GiB", $2 / 1048576}' /proc/meminfo)
commit=$(git rev-parse --short HEAD)
git diff --quiet HEAD -- src crates || commit="$commit (with uncommitted changes to src or crates)"

say "# Benchmarks" "" \
    "Written whole by \`bash scripts/benchmarks.sh\` (do not edit by hand). Date: $(now)." \
    "Machine: $(nproc) cores ($cpu), $mem, load average $(cut -d' ' -f1-3 /proc/loadavg) at the start" \
    "(shared: compare times within one table). Commit: $commit. Each table names the command" \
    "that regenerates it alone (\`spacewise\` is \`target/release/spacewise\`); lengths in metres." ""

say "## 1. The real labelled room (S3DIS, issue 27)" ""
run real --real ../shared/real
cat "$out/real.md" >>"$doc"
say "" \
    "Door O4's annotated extent runs past its open leaf's hinge to the corner column's face (hidden by the leaf)," \
    "door O3's, on the same wall beside a column too, starts at its hinge: no one rule meets both." ""
"$bin" reconstruct --cloud ../shared/real/floor_a/cloud.ply --out "$out/floor_a" >/dev/null 2>&1
say "\`floor_a\` has no reference: where its model is doubtful (issue 28), $(now). Command: \`spacewise reconstruct --cloud ../shared/real/floor_a/cloud.ply --out out/floor_a && spacewise check --model out/floor_a/model.json --cloud ../shared/real/floor_a/cloud.ply\`" '```'
"$bin" check --model "$out/floor_a/model.json" --cloud ../shared/real/floor_a/cloud.ply \
    | sed "s#$out/floor_a/##" >>"$doc"
say '```' ""

say "## 2. Real architects' models (\`../shared/ifc\`, issue 29)" ""
if "$bin" benchmark --help | grep -q -- '--ifc'; then
    run ifc --ifc ../shared/ifc
    cat "$out/ifc.md" >>"$doc"
    say ""
else
    say "\`spacewise benchmark --ifc ../shared/ifc\`: not yet available in this build." ""
fi

say "## 3. Real-room features on generated buildings (issue 27)" "" \
    "The 12 buildings of section 4 with \`synth --tall-windows --bands --open-doors --columns" \
    "--off-plane\`; the columns column counts the reference's columns." ""
run features --real-features
awk '/^With /{f=1; next} f' "$out/features.md" | sed '/./,$!d' >>"$doc"
say "" "Each feature alone (the **all** row of \`spacewise benchmark --FEATURE\`'s features table):" ""
say "| feature | | walls matched | δ length mean (m) | δ length worst wall (m) | δ thickness exterior (m) | completeness 10 cm | openings P | openings R | room IoU mean | room IoU min | columns |" \
    "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
rows=""
for f in tall-windows bands open-doors columns off-plane; do
    t=$(date +%s)
    "$bin" benchmark --"$f" --out "$out/$f" >"$out/$f.md"
    rows="$rows --$f $(( $(date +%s) - t )) s;"
    all_row "$out/$f.md" | sed "s/^| \*\*all\*\* |/| \`--$f\` |/" >>"$doc"
done
say "| target (issue 27) | | | ≤ 0.02 | | ≤ 0.03 | ≥ 0.95 | ≥ 0.9 | ≥ 0.9 | | | |" "" \
    "$(now). Commands: \`spacewise benchmark --tall-windows\` and so on, one flag each (times:$rows)." ""

say "## 4. Classic generated buildings: a Table 4.3" "" \
    "12 buildings from \`spacewise synth\` (seeds 100–111; ~400 000 points each): easy is the" \
    "thesis's data set 1 quality (2 mm noise); medium rotated, 4 mm noise, 2 % mislabels, clutter," \
    "L-shaped rooms, false ceilings; hard data set 3 quality (8 mm noise, outliers, 5 % mislabels," \
    "one station per room, labels on floor or ceiling, georeferenced). Reconstructed from the" \
    "in-memory cloud with the generator's adjacency (default preset), scored by \`eval\`; the time" \
    "is the pipeline alone. Openings are matched one to one (same type, centres within 0.3 m)." ""
run classic
cat "$out/classic.md" >>"$doc"
say ""

say "## 5. Angled plans (issue 9)" "" \
    "\`synth --layout angled\`: a wing at 30–45° with its own corridor, a chamfered corner, a" \
    "diagonal store; easy to hard as above." ""
run angled --plans angled --first-seed 300 --count 6
cat "$out/angled.md" >>"$doc"
say ""

say "## 6. Raw scans, and whole buildings (issues 10, 11)" "" \
    "The 12 buildings of section 4 from their raw clouds (coordinates only), segmented without" \
    "and with the generator's stations, then reconstructed; rooms matched to the reference by" \
    "overlap; per-point classes as precision / recall against each point's true surface." ""
run raw --raw
sed -e :a -e '/^\n*$/{$d;N;ba' -e '}' "$out/raw.md" >>"$doc"
say "" "### Whole buildings of 2 and 3 storeys, labelled" "" \
    "Six buildings (\`synth --storeys\`), easy to hard, a slab and stairs between storeys." ""
run storeys --storeys 3 --count 6
cat "$out/storeys.md" >>"$doc"
say "" "### The same buildings, raw" ""
run storeys-raw --storeys 3 --count 6 --raw
cat "$out/storeys-raw.md" >>"$doc"
say ""

say "## 7. Reading speed" ""
if [ "$quick" = 1 ]; then
    echo "benchmarks.sh: --quick: reading speed kept from BENCHMARKS.md" >&2
    if grep -q '^<!-- bench-read -->' BENCHMARKS.md 2>/dev/null; then
        say "(Kept by \`--quick\` from an earlier run of this script; its date is its own.)" ""
        awk '/^<!-- bench-read -->/{f=1} f; /^<!-- \/bench-read -->/{f=0}' BENCHMARKS.md >>"$doc"
        say ""
    else
        say "Not run (\`--quick\`), and no earlier table to keep." ""
    fi
else
    echo "benchmarks.sh: scripts/bench-read.py --rounds 5 ($(now))" >&2
    t=$(date +%s)
    read_md=$("$python" scripts/bench-read.py --rounds 5 --bin "$bin" --python "$python")
    say "<!-- bench-read -->" "$read_md" "" \
        "$(( $(date +%s) - t )) s (files made once in /tmp/spacewise-bench-read). Command:" \
        "\`python3 scripts/bench-read.py --rounds 5\`." "<!-- /bench-read -->" ""
fi
say "Files from \`spacewise synth\` (seeds 41, 30, 40, 50); pyarrow reads the headerless" \
    "\`x y z class\` lines, the storey rows \`cloud.txt\` and \`cloud.laz\` with \`reconstruct --cloud\`;" \
    "Python's start and imports are counted for pyarrow and laspy. \`reconstruct\` / \`info\` is" \
    "the pipeline's own cost over reading." ""

cat >>"$doc" <<'EOF'
## What the generator imitates, and what it cannot yet

Imitated by `spacewise synth`: range noise, outliers and mislabelled points; labels leaking
through doors; scan shadows behind furniture; cupboards against walls and in front of windows;
false ceilings; doors, windows with reveals, an entrance; rotated and georeferenced storeys;
wings at 30–45°, chamfers and diagonal walls (`--layout angled`); several storeys with slabs
and stairs (`--storeys`); and the real room's features (`--real-features`): tall windows set in
a recess with frames, mullions and glass (`--tall-windows`), bands at the top of window walls
(`--bands`), door leaves standing open (`--open-doors`), pilasters and corner columns
(`--columns`, `--pilasters`), wall faces off plane by a bow, a wave or a lean (`--off-plane`).

Not yet (known gaps between these tables and real scans): curtain boxes and radiators under
windows; free-standing columns in mid-room; walls a fraction of a degree off the storey's
directions; mixed-pixel and multipath returns at edges, and intensity; registration errors
between stations (a wall seen twice a few millimetres apart); floors that sag or slope (the
generated ones are flat, so storey elevations and slab thicknesses come out exact). Real
architects' layouts are scanned by `synth --from-ifc` (section 2).

## Not regenerated here

Tables too slow or needing other tools; run each by hand:
- regularisation (issue 12): `spacewise benchmark --regularise` and `... --plans angled
  --first-seed 300 --count 6 --regularise`;
- held-out seeds: `spacewise benchmark --first-seed 200 --count 24`, `... --plans angled
  --first-seed 360 --count 12`, `... --raw --first-seed 200`;
- pilasters in every window bay (issue 9): `spacewise benchmark --pilasters 1` and `... --plans
  angled --first-seed 300 --count 6 --pilasters 1`;
- wall time and peak memory: `spacewise synth --seed 1 --points 400000 --out /tmp/p400`, then
  `/usr/bin/time -f "%e s %M KB" spacewise reconstruct --cloud /tmp/p400/cloud.ply --out /tmp/p400/o`;
- scale, 1 M to 100 M points, and raw scans at 100 M points: `spacewise synth --seed 40 --points
  100000000 --formats laz --out /tmp/s40` (add `--raw` for the raw scan), then `bash
  scripts/bench-scale.sh /tmp/s40/cloud.laz 3`;
- criterion, readers and heavy stages: `cargo bench -p spacewise-bench -- --quick`;
- `report.html` of a 3 M-point storey in Chromium: `spacewise synth --seed 30 --points 3000000
  --formats laz --out /tmp/s30`, `spacewise reconstruct --cloud /tmp/s30/cloud.laz --out /tmp/s30/out`,
  `node scripts/check_report.js /tmp/s30/out/{report.html,model.json} /tmp/s30/out` (after setup-checkers.sh);
- fuzz campaign over every input format (about 35 minutes): `target/release/spacewise-fuzz
  campaign --bin target/release/spacewise --mutants 20400 --seed 100001 --dir out/fuzz`;
- fault tests of the output transaction: `cargo test --release --test faults -- --nocapture`;
- the Python package's overhead and a Dask batch: `python scripts/bench-python.py overhead
  target/release/spacewise FILE.ply 15` and `python scripts/bench-python.py dask OUT IN/*.laz`.
EOF

say "" "The whole script took $(( $(date +%s) - start )) s."
mv "$doc" BENCHMARKS.md
trap - EXIT
echo "benchmarks.sh: BENCHMARKS.md written ($(wc -l <BENCHMARKS.md) lines, $(( $(date +%s) - start )) s)" >&2
