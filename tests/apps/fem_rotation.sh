#!/bin/bash
# FEM part placement `Geometry/Rotation axis`, `Rotation angle`, `Offset` (fem/README.md): the
# surface `tuberflow fem-surface` writes for the blade turned by -90 deg about y and moved by
# (0.25, 0, 0.205) m (inputs/paper2/blade_part.prm's placement) is the unturned blade's surface
# mapped by x -> R_y(-90 deg) x + offset, vertex for vertex, to the STL's 7 digits (theory: a
# rigid placement of the mesh; rotation before translation). Usage: fem_rotation.sh EXE ROOT WORK
set -u
exe=$1 root=$2 work=$3
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$work" && mkdir -p "$work"
part=$root/inputs/paper2/blade_part.prm
grep -q "set Rotation angle     = -90" "$part" || fail "blade_part.prm's placement changed: update this test"
sed -e '/set Rotation axis/d' -e '/set Rotation angle/d' -e '/set Offset/d' "$part" > "$work/plain.prm"
"$exe" fem-surface "$part" --boundary-ids 1,2,3 --output "$work/placed.stl" > /dev/null || fail "placed part"
"$exe" fem-surface "$work/plain.prm" --boundary-ids 1,2,3 --output "$work/plain.stl" > /dev/null || fail "plain part"
python3 - "$work" <<'PY' || fail "the placed surface is not the rotated and shifted plain one"
import math, sys
w = sys.argv[1]
def vertices(f):
    return [tuple(float(v) for v in l.split()[1:4]) for l in open(f) if l.split()[:1] == ["vertex"]]
plain, placed = vertices(w + "/plain.stl"), vertices(w + "/placed.stl")
a = math.radians(-90.0)
c, s = math.cos(a), math.sin(a)
def place(p):  # right-handed about +y, then the offset
    x, y, z = p
    return (c * x + s * z + 0.25, y, -s * x + c * z + 0.205)
err = max(math.dist(place(p), q) for p, q in zip(plain, placed))
print("%d vertices, largest |R X + d - x_placed| = %.3g m (tolerance 1e-6 m)" % (len(plain), err))
sys.exit(0 if len(plain) == len(placed) > 0 and err < 1e-6 else 1)
PY
echo "PASS"
