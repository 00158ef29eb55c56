#!/usr/bin/env bash
# usage: corrupt_checkpoint.sh TUBERFLOW CASE.prm WORKDIR
# A damaged checkpoint given to `run --restart` (issue 17): a 100-step run of CASE writes its final
# checkpoint; then (1) the file cut at a quarter, half and three quarters, and (2) ten copies with
# 64 bytes each overwritten by random values (fixed seeds) are each given to --restart. A cut file
# must give exit 2 with a message naming the file and no output directory; a changed one exit 2 the
# same way, or 0 when the changed bytes were values a checkpoint may hold - never a crash or
# another exit code.
set -u
exe=$1 case=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
"$exe" run "$case" --output "$work/good" --set "Simulation/end time=0.005" \
  --set "Output/final checkpoint=true" > "$work/good.log" 2>&1 || fail "the run that writes the checkpoint: $(cat "$work/good.log")"
ck=$work/good/checkpoint.h5
size=$(stat -c %s "$ck")
try() { # try FILE ALLOWED_CODES: runs the restart, checks the code, the message and the output
  local f=$1 allowed=$2 out=$work/out_$(basename "$1" .h5)
  err=$("$exe" run "$case" --output "$out" --restart "$f" 2>&1 >/dev/null)
  rc=$?
  [[ " $allowed " == *" $rc "* ]] || fail "$(basename "$f"): exit code $rc (allowed: $allowed): $err"
  if [ $rc -eq 2 ]; then
    grep -qF -- "$f" <<<"$err" || fail "$(basename "$f"): the message does not name the file: $err"
    [ ! -e "$out" ] || fail "$(basename "$f"): output $out was created"
  fi
  echo "ok  $(basename "$f"): exit $rc${err:+; $(head -n 1 <<<"$err")}"
}
for q in 1 2 3; do
  head -c $((size * q / 4)) "$ck" > "$work/cut_$q.h5"
  try "$work/cut_$q.h5" 2
done
for seed in $(seq 10); do
  python3 - "$ck" "$work/changed_$seed.h5" "$seed" <<'PY'
import random, sys
data = bytearray(open(sys.argv[1], "rb").read())
rng = random.Random(int(sys.argv[3]))
for i in rng.sample(range(len(data)), 64):
    data[i] = rng.randrange(256)
open(sys.argv[2], "wb").write(data)
PY
  try "$work/changed_$seed.h5" "0 2"
done
echo PASS
