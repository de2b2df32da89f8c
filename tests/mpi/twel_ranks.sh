#!/usr/bin/env bash
# Rank-count invariance of the meso model's projection (reference: exact — the
# partition must not change what is deposited or read, only who computes it):
# crates/twel/tests/ranks.rs on 2 and 3 ranks compares bit for bit (to_bits)
# each rank's owned solid fraction, force density, grain velocities and
# solid fraction read back with the one-rank answer, both kernels, and the
# global sums of solid volume and force.
set -euo pipefail
cd "$(dirname "$0")/../.."
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
bin=$(cargo test --release -p octograin-twel --test ranks --no-run --message-format=json 2>/dev/null |
  python3 -c 'import sys, json
for line in sys.stdin:
    d = json.loads(line)
    if d.get("reason") == "compiler-artifact" and d.get("target", {}).get("name") == "ranks" and d.get("executable"):
        print(d["executable"])')
[ -x "$bin" ] || { echo "FAIL: the ranks test did not build"; exit 1; }
for n in 2 3; do
  mpirun --bind-to none --oversubscribe -n "$n" "$bin" || { echo "FAIL: projection on $n ranks"; exit 1; }
done
# The meso case file through `octograin run` (cases/twel_small.toml: 48 grains
# settling in a closed box, Gaussian kernel, stochastic drag, 40 steps, a
# checkpoint every 20): the same checksum (flow and grains), steps and mean grain
# velocity on 1 and 2 ranks, and again when resumed (reference: exact, a restart
# continues bit for bit, the fluid fraction of the last step and each grain's C'
# kept as bit patterns) on 2 ranks from the 1-rank checkpoint of step 20 and on
# 1 rank from the 2-rank one.
BIN=${OCTOGRAIN:-$PWD/target/release/octograin}
[ -x "$BIN" ] || { echo "FAIL: no $BIN (cargo build --release)"; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mesosum() { python3 -c 'import sys, json
d = json.load(sys.stdin)
print(d["checksum"], d["steps"], d["cells"], d["grains"], repr(d["time"]))
print(" ".join(repr(v) for v in d["mean_velocity"]))'; }
CASE=cases/twel_small.toml
"$BIN" run "$CASE" --json --no-progress --out "$tmp/w1" | mesosum > "$tmp/w1.txt"
mpirun --bind-to none --oversubscribe -n 2 "$BIN" run "$CASE" --json --no-progress --out "$tmp/w2" | mesosum > "$tmp/w2.txt"
echo "run $CASE, 1 rank vs 2 ranks:"; paste "$tmp/w1.txt" "$tmp/w2.txt"
grep -q " 40 " "$tmp/w1.txt" || { echo "FAIL: the meso run did not make its 40 steps"; exit 1; }
diff "$tmp/w1.txt" "$tmp/w2.txt" || { echo "FAIL: the meso run differs between 1 and 2 ranks"; exit 1; }
cp -r "$tmp/w1" "$tmp/w3"
mpirun --bind-to none --oversubscribe -n 2 "$BIN" run "$CASE" --json --no-progress --out "$tmp/w3" \
  --restart "$tmp/w1/twel_small_000020.twel.ckpt.h5" | mesosum > "$tmp/w3.txt"
cp -r "$tmp/w2" "$tmp/w4"
"$BIN" run "$CASE" --json --no-progress --out "$tmp/w4" \
  --restart "$tmp/w2/twel_small_000020.twel.ckpt.h5" | mesosum > "$tmp/w4.txt"
echo "run $CASE straight (1 rank) vs resumed at step 20 on 2 ranks vs on 1 rank from 2:"
paste "$tmp/w1.txt" "$tmp/w3.txt" "$tmp/w4.txt"
diff "$tmp/w1.txt" "$tmp/w3.txt" || { echo "FAIL: resumed on 2 ranks, the meso run differs"; exit 1; }
diff "$tmp/w1.txt" "$tmp/w4.txt" || { echo "FAIL: resumed on 1 rank from 2 ranks, the meso run differs"; exit 1; }
cmp "$tmp/w1/twel_small_monitor.csv" "$tmp/w3/twel_small_monitor.csv" || { echo "FAIL: the resumed monitor differs"; exit 1; }
# The settling sphere of `validate meso-settling --quick` (one sphere, Gaussian
# kernel, cells of 2 d, to t = 0.1 s): the same U_t bits on 1 and 2 ranks
# (reference: exact, as above).
settled() { python3 -c 'import sys, json
d = json.load(sys.stdin)
for f in d["figures"]:
    print(f["name"], f["metric"], repr(f["value"]), f["cells"], f["steps"])'; }
"$BIN" validate meso-settling --quick --json | settled > "$tmp/s1.txt"
mpirun --bind-to none --oversubscribe -n 2 "$BIN" validate meso-settling --quick --json | settled > "$tmp/s2.txt"
echo "validate meso-settling --quick, 1 rank vs 2 ranks:"; paste "$tmp/s1.txt" "$tmp/s2.txt"
grep -q "U_t" "$tmp/s1.txt" || { echo "FAIL: no U_t printed"; exit 1; }
diff "$tmp/s1.txt" "$tmp/s2.txt" || { echo "FAIL: the settling sphere differs between 1 and 2 ranks"; exit 1; }
# The fluidized bed (tests/cases/good/twel_bed_short.toml: the 2000 grains of
# cases/twel_fluidized_bed.toml blown through from the floor, an inlet and an
# outflow side, Gaussian kernel, stochastic drag, its first 50 steps): the same
# checksum, steps and mean grain velocity on 1 and 2 ranks (reference: exact,
# as above).
BED=tests/cases/good/twel_bed_short.toml
"$BIN" run "$BED" --json --no-progress --out "$tmp/b1" | mesosum > "$tmp/b1.txt"
mpirun --bind-to none --oversubscribe -n 2 "$BIN" run "$BED" --json --no-progress --out "$tmp/b2" | mesosum > "$tmp/b2.txt"
echo "run $BED, 1 rank vs 2 ranks:"; paste "$tmp/b1.txt" "$tmp/b2.txt"
grep -q " 50 " "$tmp/b1.txt" || { echo "FAIL: the bed did not make its 50 steps"; exit 1; }
diff "$tmp/b1.txt" "$tmp/b2.txt" || { echo "FAIL: the fluidized bed differs between 1 and 2 ranks"; exit 1; }
echo "twel_ranks: ok"
