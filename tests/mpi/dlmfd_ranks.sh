#!/usr/bin/env bash
# Rank-count invariance of the DLM/FD coupling (reference: exact — the partition
# must not change what the coupling computes, only who computes it): the quick
# fixed-sphere case (sphere-re20 --quick, adaptive, 4 and 8 cells/D; most leaves sit
# in the refined shell of the first root, so the two ranks' Morton ranges split near
# the sphere — not asserted here) prints the same C_D bits, cells and steps on 1 and
# 2 ranks, and on 1 and 2 threads; the same for the control-volume C_D beside it
# (`dlmfd::control_volume`: its sums are the exact reductions).
set -euo pipefail
cd "$(dirname "$0")/../.."
BIN=${OCTOGRAIN:-$PWD/target/release/octograin}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
vals() { python3 -c 'import sys, json
d = json.load(sys.stdin)
for f in d["figures"]:
    if f["metric"] in ("C_D", "C_D (control volume)"):
        print(f["name"], f["metric"].replace(" ", "_"), repr(f["value"]), f["cells"], f["steps"])'; }
RAYON_NUM_THREADS=1 "$BIN" validate sphere-re20 --quick --json | vals > "$tmp/one.txt"
mpirun --bind-to none --oversubscribe -n 2 -x RAYON_NUM_THREADS=1 "$BIN" validate sphere-re20 --quick --json | vals > "$tmp/two.txt"
echo "validate sphere-re20 --quick, 1 rank vs 2 ranks:"; paste "$tmp/one.txt" "$tmp/two.txt"
[ "$(grep -c " C_D " "$tmp/one.txt")" -ge 2 ] || { echo "FAIL: no C_D printed"; exit 1; }
[ "$(grep -c " C_D_(control_volume) " "$tmp/one.txt")" -ge 2 ] || { echo "FAIL: no control-volume C_D printed"; exit 1; }
diff "$tmp/one.txt" "$tmp/two.txt" || { echo "FAIL: C_D differs between 1 and 2 ranks"; exit 1; }
# The same on 1 rank of 2 threads (reference: exact — the red-black sweeps relax
# their rows, the in-place and the deferred ones, in parallel chunks; each row is a
# function of the values at the start of its half-sweep alone, `multigrid/cycle.rs`)
RAYON_NUM_THREADS=2 "$BIN" validate sphere-re20 --quick --json | vals > "$tmp/threads.txt"
echo "validate sphere-re20 --quick, 1 thread vs 2 threads:"; paste "$tmp/one.txt" "$tmp/threads.txt"
diff "$tmp/one.txt" "$tmp/threads.txt" || { echo "FAIL: C_D differs between 1 and 2 threads"; exit 1; }
# A free, settling sphere (ten Cate E4, --quick: 6 cells/D, the first 0.25 s of the
# fall) whose refined shell holds most leaves, so that on 2 ranks both own cells of
# its constraint (asserted: "ranks holding the sphere" = 2): the same u_max bits,
# cells and steps on 1 and 2 ranks.
settle() { python3 -c 'import sys, json
d = json.load(sys.stdin)
for f in d["figures"]:
    if f["metric"] in ("u_max", "ranks holding the sphere", "final gap to the floor (m)"):
        print(f["metric"], repr(f["value"]), f["cells"], f["steps"])'; }
"$BIN" validate ten-cate-e4 --quick --json | settle > "$tmp/s1.txt"
mpirun --bind-to none --oversubscribe -n 2 "$BIN" validate ten-cate-e4 --quick --json | settle > "$tmp/s2.txt"
echo "validate ten-cate-e4 --quick, 1 rank vs 2 ranks:"; paste "$tmp/s1.txt" "$tmp/s2.txt"
grep -q "^ranks holding the sphere 2.0 " "$tmp/s2.txt" || { echo "FAIL: the sphere does not straddle the two ranks"; exit 1; }
diff <(grep -v "^ranks" "$tmp/s1.txt") <(grep -v "^ranks" "$tmp/s2.txt") || { echo "FAIL: the settling sphere differs between 1 and 2 ranks"; exit 1; }
# The same run checkpointed (--checkpoint, reference: exact, a resumed run continues
# bit for bit): stopped on 1 rank after 15 steps, resumed on 2 ranks from the folder.
if "$BIN" validate ten-cate-e4 --quick --json --checkpoint "$tmp/ck" --stop-after-steps 15 > /dev/null 2> "$tmp/stop.txt"; then
  echo "FAIL: --stop-after-steps 15 did not stop the run"; exit 1
fi
grep -q "stopped at step 15 " "$tmp/stop.txt" || { echo "FAIL: no pause message"; cat "$tmp/stop.txt"; exit 1; }
mpirun --bind-to none --oversubscribe -n 2 "$BIN" validate ten-cate-e4 --quick --json --checkpoint "$tmp/ck" | settle > "$tmp/s3.txt"
echo "validate ten-cate-e4 --quick, 1 rank straight vs stopped at step 15 and resumed on 2 ranks:"; paste "$tmp/s1.txt" "$tmp/s3.txt"
diff <(grep -v "^ranks" "$tmp/s1.txt") <(grep -v "^ranks" "$tmp/s3.txt") || { echo "FAIL: the resumed settling sphere differs"; exit 1; }
# A DLM/FD case file through `octograin run` (an imposed cube and a free sphere,
# tests/cases/good/dlmfd_cube_and_sphere.toml, 5 steps, here with a checkpoint
# every 2 steps): the same velocity checksum, particle centres and multiplier
# point counts (interior points summed over the ranks) on 1 and 2 ranks, and again when resumed (reference: exact, a restart continues bit for
# bit) on 2 ranks from the 1-rank checkpoint of step 2 and on 1 rank from the
# 2-rank checkpoint of step 4.
runsum() { python3 -c 'import sys, json
d = json.load(sys.stdin)
print(d["checksum"], d["steps"], d["cells"], d["boundary_points"], d["interior_points"])
for p in d["particles"]:
    print(p["index"], repr(p["centre"]), repr(p["force"]), repr([c["force"] + c["torque"] for c in p["control_volume"]]))'; }
CASE="$tmp/cs.toml"
sed 's/^every = 0$/every = 0\ncheckpoint_every = 2/' tests/cases/good/dlmfd_cube_and_sphere.toml > "$CASE"
grep -q "^checkpoint_every = 2$" "$CASE" || { echo "FAIL: no checkpoint_every in $CASE"; exit 1; }
"$BIN" run "$CASE" --json --no-progress --out "$tmp/r1" | runsum > "$tmp/r1.txt"
mpirun --bind-to none --oversubscribe -n 2 "$BIN" run "$CASE" --json --no-progress --out "$tmp/r2" | runsum > "$tmp/r2.txt"
echo "run $CASE, 1 rank vs 2 ranks:"; paste "$tmp/r1.txt" "$tmp/r2.txt"
diff "$tmp/r1.txt" "$tmp/r2.txt" || { echo "FAIL: the DLM/FD run differs between 1 and 2 ranks"; exit 1; }
cp -r "$tmp/r1" "$tmp/r3"
mpirun --bind-to none --oversubscribe -n 2 "$BIN" run "$CASE" --json --no-progress --out "$tmp/r3" \
  --restart "$tmp/r1/cs_000002.dlmfd.ckpt.h5" | runsum > "$tmp/r3.txt"
cp -r "$tmp/r2" "$tmp/r4"
"$BIN" run "$CASE" --json --no-progress --out "$tmp/r4" \
  --restart "$tmp/r2/cs_000004.dlmfd.ckpt.h5" | runsum > "$tmp/r4.txt"
echo "run $CASE straight (1 rank) vs resumed at step 2 on 2 ranks vs at step 4 on 1 rank:"
paste "$tmp/r1.txt" "$tmp/r3.txt" "$tmp/r4.txt"
diff "$tmp/r1.txt" "$tmp/r3.txt" || { echo "FAIL: resumed on 2 ranks, the DLM/FD run differs"; exit 1; }
diff "$tmp/r1.txt" "$tmp/r4.txt" || { echo "FAIL: resumed on 1 rank from 2 ranks, the DLM/FD run differs"; exit 1; }
# The free non-convex L (tests/cases/good/dlmfd_composite_settling.toml: two boxes
# glued, its glued face without multiplier points): the same checksum, centre,
# force and point counts on 1 and 2 ranks (reference: exact, as above).
"$BIN" run tests/cases/good/dlmfd_composite_settling.toml --json --no-progress --out "$tmp/l1" | runsum > "$tmp/l1.txt"
mpirun --bind-to none --oversubscribe -n 2 "$BIN" run tests/cases/good/dlmfd_composite_settling.toml --json --no-progress --out "$tmp/l2" | runsum > "$tmp/l2.txt"
echo "run dlmfd_composite_settling.toml, 1 rank vs 2 ranks:"; paste "$tmp/l1.txt" "$tmp/l2.txt"
diff "$tmp/l1.txt" "$tmp/l2.txt" || { echo "FAIL: the composite run differs between 1 and 2 ranks"; exit 1; }
# The same L with the MAC faces inside held rigid (dlmfd.rigid_faces = true,
# `Forcing::hold_faces`: each face from its own values and the ghosts'), 1 vs 2
# ranks (reference: exact, as above); and the option must change the run.
sed 's/^\[dlmfd\]$/[dlmfd]\nrigid_faces = true/' tests/cases/good/dlmfd_composite_settling.toml > "$tmp/lf.toml"
grep -q "^rigid_faces = true$" "$tmp/lf.toml" || { echo "FAIL: no [dlmfd] table to set rigid_faces in"; exit 1; }
"$BIN" run "$tmp/lf.toml" --json --no-progress --out "$tmp/f1" | runsum > "$tmp/f1.txt"
mpirun --bind-to none --oversubscribe -n 2 "$BIN" run "$tmp/lf.toml" --json --no-progress --out "$tmp/f2" | runsum > "$tmp/f2.txt"
echo "run dlmfd_composite_settling.toml with rigid_faces, 1 rank vs 2 ranks:"; paste "$tmp/f1.txt" "$tmp/f2.txt"
diff "$tmp/f1.txt" "$tmp/f2.txt" || { echo "FAIL: the composite run with rigid_faces differs between 1 and 2 ranks"; exit 1; }
if diff -q "$tmp/l1.txt" "$tmp/f1.txt" > /dev/null; then echo "FAIL: rigid_faces did not change the run"; exit 1; fi
# 24 free particles, more than dlmfd::nearby's LINEAR_MAX, with rigid faces
# (tests/cases/good/dlmfd_24_particles.toml): the interior points, the held faces,
# the refinement, the weights and the fluid moments found through the index, the
# same bits on 1 and 2 ranks (reference: exact, as above).
"$BIN" run tests/cases/good/dlmfd_24_particles.toml --json --no-progress --out "$tmp/m1" | runsum > "$tmp/m1.txt"
mpirun --bind-to none --oversubscribe -n 2 "$BIN" run tests/cases/good/dlmfd_24_particles.toml --json --no-progress --out "$tmp/m2" | runsum > "$tmp/m2.txt"
echo "run dlmfd_24_particles.toml, 1 rank vs 2 ranks:"; paste "$tmp/m1.txt" "$tmp/m2.txt" | sed -n 1,4p
diff "$tmp/m1.txt" "$tmp/m2.txt" || { echo "FAIL: the 24-particle run differs between 1 and 2 ranks"; exit 1; }
# Two free spheres thrown at each other across x = 1, the boundary between the two
# root cubes (and the two ranks), collide through the DEM
# (tests/cases/good/dlmfd_collision.toml): the same bits on 1 and 2 ranks, and
# resumed on 2 ranks from the 1-rank checkpoint of step 3, when they overlap (in
# contact), and on 1 rank from the 2-rank one of step 4 (reference: exact).
contactsum() { python3 -c 'import sys, json
d = json.load(sys.stdin)
print(d["checksum"], d["steps"], d["cells"], d["boundary_points"], d["interior_points"])
for p in d["particles"]:
    print(p["index"], repr(p["centre"]), repr(p["velocity"]), repr(p["omega"]))'; }
CASE="$tmp/coll.toml"
sed 's/^every = 0$/every = 0\ncheckpoint_every = 1/' tests/cases/good/dlmfd_collision.toml > "$CASE"
grep -q "^checkpoint_every = 1$" "$CASE" || { echo "FAIL: no checkpoint_every in $CASE"; exit 1; }
"$BIN" run "$CASE" --json --no-progress --out "$tmp/k1" | contactsum > "$tmp/k1.txt"
mpirun --bind-to none --oversubscribe -n 2 "$BIN" run "$CASE" --json --no-progress --out "$tmp/k2" | contactsum > "$tmp/k2.txt"
python3 - "$tmp/k1/coll_particles.csv" <<'PY' || { echo "FAIL: the spheres were not in contact at step 3"; exit 1; }
import csv, math, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if r["step"] == "3"]
a, b = ([float(r[k]) for k in "xyz"] for r in rows)
gap = math.dist(a, b) - 0.25
print(f"gap at step 3: {gap:.5f} (negative: in contact)")
sys.exit(0 if gap < 0 else 1)
PY
cp -r "$tmp/k1" "$tmp/k3"
mpirun --bind-to none --oversubscribe -n 2 "$BIN" run "$CASE" --json --no-progress --out "$tmp/k3" \
  --restart "$tmp/k1/coll_000003.dlmfd.ckpt.h5" | contactsum > "$tmp/k3.txt"
cp -r "$tmp/k2" "$tmp/k4"
"$BIN" run "$CASE" --json --no-progress --out "$tmp/k4" \
  --restart "$tmp/k2/coll_000004.dlmfd.ckpt.h5" | contactsum > "$tmp/k4.txt"
echo "run dlmfd_collision.toml: 1 rank, 2 ranks, resumed in contact at step 3 on 2 ranks, at step 4 on 1 rank:"
paste "$tmp/k1.txt" "$tmp/k2.txt" "$tmp/k3.txt" "$tmp/k4.txt" | sed -n 1,3p
diff "$tmp/k1.txt" "$tmp/k2.txt" || { echo "FAIL: the collision differs between 1 and 2 ranks"; exit 1; }
diff "$tmp/k1.txt" "$tmp/k3.txt" || { echo "FAIL: resumed in contact on 2 ranks, the collision differs"; exit 1; }
diff "$tmp/k1.txt" "$tmp/k4.txt" || { echo "FAIL: resumed in contact on 1 rank, the collision differs"; exit 1; }
# Two free spheres on a domain periodic along x and z
# (tests/cases/good/dlmfd_periodic_straddle.toml): sphere 0 straddles the
# periodic sides x = 0 and z = 1 at the start, its centre crosses x = 0 at step
# 3 (wrapped to x < 2; asserted), and the two collide through the DEM, periodic
# along the same axes: the same bits on 1 and 2 ranks, and resumed on 2 ranks
# from the 1-rank checkpoint of step 8 (in contact) and on 1 rank from the
# 2-rank one of step 4 (reference: exact).
CASE="$tmp/per.toml"
sed 's/^every = 0$/every = 0\ncheckpoint_every = 1/' tests/cases/good/dlmfd_periodic_straddle.toml > "$CASE"
grep -q "^checkpoint_every = 1$" "$CASE" || { echo "FAIL: no checkpoint_every in $CASE"; exit 1; }
"$BIN" run "$CASE" --json --no-progress --out "$tmp/p1" | contactsum > "$tmp/p1.txt"
mpirun --bind-to none --oversubscribe -n 2 "$BIN" run "$CASE" --json --no-progress --out "$tmp/p2" | contactsum > "$tmp/p2.txt"
python3 - "$tmp/p1/per_particles.csv" <<'PY' || { echo "FAIL: sphere 0 did not cross the periodic side x = 0"; exit 1; }
import csv, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if r["particle"] == "0"]
x = [float(r["x"]) for r in rows]
wraps = [rows[k + 1]["step"] for k in range(len(x) - 1) if x[k + 1] > x[k] + 1.0]
print(f"sphere 0 wrapped through x = 0 at step {wraps}")
sys.exit(0 if wraps == ["3"] and all(0.0 <= v < 2.0 for v in x) else 1)
PY
cp -r "$tmp/p1" "$tmp/p3"
mpirun --bind-to none --oversubscribe -n 2 "$BIN" run "$CASE" --json --no-progress --out "$tmp/p3" \
  --restart "$tmp/p1/per_000008.dlmfd.ckpt.h5" | contactsum > "$tmp/p3.txt"
cp -r "$tmp/p2" "$tmp/p4"
"$BIN" run "$CASE" --json --no-progress --out "$tmp/p4" \
  --restart "$tmp/p2/per_000004.dlmfd.ckpt.h5" | contactsum > "$tmp/p4.txt"
echo "run dlmfd_periodic_straddle.toml: 1 rank, 2 ranks, resumed at step 8 on 2 ranks, at step 4 on 1 rank:"
paste "$tmp/p1.txt" "$tmp/p2.txt" "$tmp/p3.txt" "$tmp/p4.txt" | sed -n 1,3p
diff "$tmp/p1.txt" "$tmp/p2.txt" || { echo "FAIL: the periodic run differs between 1 and 2 ranks"; exit 1; }
diff "$tmp/p1.txt" "$tmp/p3.txt" || { echo "FAIL: resumed on 2 ranks, the periodic run differs"; exit 1; }
diff "$tmp/p1.txt" "$tmp/p4.txt" || { echo "FAIL: resumed on 1 rank, the periodic run differs"; exit 1; }
# A short bed of inserted particles thrown onto an inlet, the DEM holding them
# above it (tests/cases/good/dlmfd_bed_short.toml): the same bits on 1 and 2
# ranks (reference: exact, as above).
"$BIN" run tests/cases/good/dlmfd_bed_short.toml --json --no-progress --out "$tmp/b1" | runsum > "$tmp/b1.txt"
mpirun --bind-to none --oversubscribe -n 2 "$BIN" run tests/cases/good/dlmfd_bed_short.toml --json --no-progress --out "$tmp/b2" | runsum > "$tmp/b2.txt"
echo "run dlmfd_bed_short.toml, 1 rank vs 2 ranks:"; paste "$tmp/b1.txt" "$tmp/b2.txt" | sed -n 1,3p
diff "$tmp/b1.txt" "$tmp/b2.txt" || { echo "FAIL: the short bed differs between 1 and 2 ranks"; exit 1; }
echo "dlmfd_ranks: ok"
