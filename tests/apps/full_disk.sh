#!/usr/bin/env bash
# usage: full_disk.sh TUBERFLOW CASE.prm WORKDIR [MPIEXEC...]
# The disk fills during output (issue 17): the run writes into a 400 kB tmpfs (mounted here: the
# test runs as root, as CI does; a file-size limit, ulimit -f, would stop Open MPI's own start-up
# first) with a 115 kB snapshot every 100 steps. Passes when the run ends with exit code 1 and a
# message naming the file it could not write and the reason (no space left on the device),
# not a crash; and everything written before is intact: every file under a final name is
# complete (each snapshot the XDMF index names exists under its final name, is an HDF5 file and
# has the size of the first; timeseries.csv lines all complete), only .part files are partial.
# With MPIEXEC the run is on 2 ranks: a write error must end both (an error on one rank alone
# left the other waiting in the next collective HDF5 call: a hang, here a failure after 120 s).
set -uo pipefail
exe=$1 case=$2 work=$3
shift 3
launch=(timeout 120)
[ $# -gt 0 ] && launch+=($* -np 2) # MPIEXEC may come as one word with its options
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$work" && mkdir -p "$work/fs"
mount -t tmpfs -o size=400k tmpfs "$work/fs" || fail "cannot mount a tmpfs on $work/fs (the test needs root)"
trap 'umount "$work/fs"' EXIT
( cd "$work/fs" && "${launch[@]}" "$exe" run "$case" --output out --set "Simulation/end time=0.1" \
    --set "Output/snapshot interval=0.005" > ../run.out 2> ../run.err )
rc=$?
err=$(grep -m1 "error (rank" "$work/run.err")
echo "exit code $rc; $err"
[ $rc -ne 124 ] || fail "the run hangs after the write error"
[ $rc -eq 1 ] || fail "exit code $rc, expected 1 (a runtime failure): $(tail -n 3 "$work/run.err")"
grep -qi "no space left on" <<<"$err" || fail "the message does not give the reason"
grep -q "out/" <<<"$err" || fail "the message does not name the file"
out=$work/fs/out
python3 - "$out" <<'PY' || fail "an output under its final name is incomplete"
import csv, os, re, sys
out = sys.argv[1]
rows = list(csv.reader(open(os.path.join(out, "timeseries.csv"), newline="")))
assert rows and all(len(r) == len(rows[0]) for r in rows), "timeseries.csv has an incomplete line"
index = open(os.path.join(out, "particles.xdmf")).read()
assert index.rstrip().endswith("</Xdmf>"), "particles.xdmf is incomplete"
named = sorted(set(re.findall(r"(snapshots/[^:\"]+\.h5):", index)))
assert named, "the index names no snapshot"
sizes = set()
for f in named:
    path = os.path.join(out, f)
    assert os.path.exists(path), f + " is named by the index but missing"
    assert open(path, "rb").read(8) == b"\x89HDF\r\n\x1a\n", f + " is not an HDF5 file"
    sizes.add(os.path.getsize(path))
assert len(sizes) == 1, "snapshots of the same particles differ in size: %s" % sizes
final = [f for f in os.listdir(os.path.join(out, "snapshots")) if f.endswith(".h5")]
assert sorted("snapshots/" + f for f in final) == named, "snapshots not in the index: %s" % final
print("ok  %d snapshots, all in the index and complete; %d time-series rows; partial: %s" % (
    len(named), len(rows) - 1, [f for f in os.listdir(os.path.join(out, "snapshots")) if f.endswith(".part")]))
PY
echo PASS
