#!/usr/bin/env bash
# DEM rank- and thread-count invariance (reference: exact — the decomposition and
# the thread pool must not change what the engine computes, only who computes it).
# The quick settled bed (2,000 spheres, 5,000 steps, history springs, walls, several
# Verlet-list rebuilds and migrations) must print the same checksum of every
# particle's position, velocity and angular velocity bits on 1 rank x 1 thread,
# 1 rank x 2 threads and 2 ranks x 1 thread.
set -euo pipefail
cd "$(dirname "$0")/../.."
BIN=${OCTOGRAIN:-$PWD/target/release/octograin}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
MPIRUN="mpirun --bind-to none --oversubscribe -n 2"
csum() { python3 -c 'import sys, json
for l in sys.stdin:
    if l.startswith("{"):
        d = json.loads(l)
        if d.get("case") == "settled-bed":
            print(d["checksum"], d["contacts"], d["rebuilds"])'; }
a=$(RAYON_NUM_THREADS=1 "$BIN" bench dem --quick --json | csum)
b=$(RAYON_NUM_THREADS=2 "$BIN" bench dem --quick --json | csum)
c=$($MPIRUN -x RAYON_NUM_THREADS=1 "$BIN" bench dem --quick --json | csum)
echo "checksum contacts rebuilds: 1x1 [$a]  1x2 [$b]  2x1 [$c]"
[ -n "$a" ] || { echo "FAIL: no checksum printed"; exit 1; }
[ "$a" = "$b" ] || { echo "FAIL: 1 and 2 threads differ"; exit 1; }
[ "$a" = "$c" ] || { echo "FAIL: 1 and 2 ranks differ"; exit 1; }
# `octograin run` of DEM case files: the same checksum on 1 and 2 ranks — spheres
# (random polydisperse insertion, walls) and cubes (non-spherical grains as ghosts
# with their shape id and orientation, wall-vertex histories migrating) and a box
# periodic in x and y (images as ghosts, also on one rank; grains wrap on migration).
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
rsum() { python3 -c 'import sys, json
d = json.load(sys.stdin)
print(d["checksum"], d["contacts"], d["rebuilds"], d["steps"])'; }
for c in dem_small dem_cubes_small dem_periodic_small; do
  a=$(RAYON_NUM_THREADS=1 "$BIN" run "cases/$c.toml" --out "$OUT/$c.1" --json --no-progress | rsum)
  b=$($MPIRUN -x RAYON_NUM_THREADS=1 "$BIN" run "cases/$c.toml" --out "$OUT/$c.2" --json --no-progress | rsum)
  echo "$c checksum contacts rebuilds steps: 1 rank [$a]  2 ranks [$b]"
  [ -n "$a" ] || { echo "FAIL: $c: no checksum printed"; exit 1; }
  [ "$a" = "$b" ] || { echo "FAIL: $c: 1 and 2 ranks differ"; exit 1; }
done
# A 1-rank checkpoint restarted on 2 ranks continues bit for bit (cubes).
sed 's/^every = 2000/every = 2000\ncheckpoint_every = 2000/' cases/dem_cubes_small.toml > "$OUT/ck.toml"
a=$(RAYON_NUM_THREADS=1 "$BIN" run "$OUT/ck.toml" --out "$OUT/ck" --json --no-progress | rsum)
b=$($MPIRUN -x RAYON_NUM_THREADS=1 "$BIN" run "$OUT/ck.toml" --out "$OUT/ck" --json --no-progress \
  --restart "$OUT/ck/ck_002000.dem.ckpt" | rsum)
echo "restart: 1 rank [$a]  restarted at step 2000 on 2 ranks [$b]"
[ "${a%% *}" = "${b%% *}" ] || { echo "FAIL: the restart on 2 ranks differs"; exit 1; }
echo "dem_ranks: ok"
