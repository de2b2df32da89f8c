#!/usr/bin/env bash
# Rank-count invariance of `octograin calibrate` (reference: exact — the micro
# runs, the filter's sums into the meso cells and the kernel do not depend on
# the partition, so the table must not either): the calibration of
# tests/cases/good/calibrate_every_key.toml (two random arrays of fixed spheres,
# 4 cells per diameter, the Gaussian kernel on meso cells of 2 d) on 1 and 2
# ranks gives the same calibration.toml byte for byte; reported again from the
# runs' records (a second call with the same --checkpoint folder, on 2 ranks)
# it gives the same bytes once more. A free array
# (tests/cases/good/calibrate_free.toml: 24 settling spheres colliding through
# the DEM, 100 samples each, the correlation time fitted) gives the same table
# on 1 and 2 ranks too, and again when stopped at step 150 on 1 rank and
# resumed on 2 (the DLM/FD and DEM checkpoints: grains that crossed the
# periodic sides are wrapped at the same steps as in the run straight through).
set -euo pipefail
cd "$(dirname "$0")/../.."
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
BIN=${OCTOGRAIN:-$PWD/target/release/octograin}
[ -x "$BIN" ] || { echo "FAIL: no $BIN (cargo build --release)"; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
CASE=tests/cases/good/calibrate_every_key.toml
"$BIN" calibrate "$CASE" --out "$tmp/c1" --checkpoint "$tmp/ck1" > "$tmp/c1.txt"
mpirun --bind-to none --oversubscribe -n 2 "$BIN" calibrate "$CASE" --out "$tmp/c2" > "$tmp/c2.txt"
grep -q "samples = " "$tmp/c1/calibration.toml" || { echo "FAIL: no table from 1 rank"; exit 1; }
cmp "$tmp/c1/calibration.toml" "$tmp/c2/calibration.toml" || { echo "FAIL: the table differs between 1 and 2 ranks"; diff "$tmp/c1/calibration.toml" "$tmp/c2/calibration.toml" || true; exit 1; }
echo "calibrate $CASE: the same table on 1 and 2 ranks ($(grep -c '^\[\[bins\]\]' "$tmp/c1/calibration.toml") bins)"
# a finished run keeps its record, not its checkpoint
rm -f "$tmp"/ck1/*.ckpt.h5
mpirun --bind-to none --oversubscribe -n 2 "$BIN" calibrate "$CASE" --out "$tmp/c3" --checkpoint "$tmp/ck1" --json > "$tmp/c3.json"
python3 -c 'import json, sys
d = json.load(open(sys.argv[1]))
assert all(r["from_record"] for r in d["runs"]), "not every array was reported from its record"' "$tmp/c3.json" || { echo "FAIL: the second call did not report from the records"; exit 1; }
cmp "$tmp/c1/calibration.toml" "$tmp/c3/calibration.toml" || { echo "FAIL: the table from the records differs"; exit 1; }
echo "calibrate $CASE from the records on 2 ranks: the same table"
FREE=tests/cases/good/calibrate_free.toml
"$BIN" calibrate "$FREE" --out "$tmp/f1" > /dev/null
mpirun --bind-to none --oversubscribe -n 2 "$BIN" calibrate "$FREE" --out "$tmp/f2" > /dev/null
grep -q "^t = " "$tmp/f1/calibration.toml" || { echo "FAIL: no correlation time fitted for the free array"; exit 1; }
cmp "$tmp/f1/calibration.toml" "$tmp/f2/calibration.toml" || { echo "FAIL: the free array's table differs between 1 and 2 ranks"; diff "$tmp/f1/calibration.toml" "$tmp/f2/calibration.toml" || true; exit 1; }
echo "calibrate $FREE: the same table on 1 and 2 ranks ($(grep -c '^t = ' "$tmp/f1/calibration.toml") bins with T)"
"$BIN" calibrate "$FREE" --out "$tmp/f3" --checkpoint "$tmp/ck3" --stop-after-steps 150 > /dev/null 2>&1 && { echo "FAIL: --stop-after-steps 150 did not stop the free array"; exit 1; }
ls "$tmp"/ck3/*.contacts.dem.ckpt > /dev/null || { echo "FAIL: no DEM checkpoint beside the stopped free array's"; exit 1; }
mpirun --bind-to none --oversubscribe -n 2 "$BIN" calibrate "$FREE" --out "$tmp/f3" --checkpoint "$tmp/ck3" > /dev/null
cmp "$tmp/f1/calibration.toml" "$tmp/f3/calibration.toml" || { echo "FAIL: the free array stopped at step 150 and resumed on 2 ranks gives another table"; diff "$tmp/f1/calibration.toml" "$tmp/f3/calibration.toml" || true; exit 1; }
echo "calibrate $FREE stopped at step 150 on 1 rank, resumed on 2: the same table"
