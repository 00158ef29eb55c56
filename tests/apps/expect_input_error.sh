#!/usr/bin/env bash
# usage: expect_input_error.sh TUBERFLOW COMMAND OUTDIR "expected message part" CASE.prm [ARGS...]
# Passes when `tuberflow COMMAND` exits with 2, prints a message containing the expected part, and
# has created no output directory. EXPECTED_EXIT (environment) expects another exit code: 1 for
# an error of the run itself (a stop with a message), not of its input. UNEXPECTED
# (environment): a text the messages must not contain (e.g. MPI_ABORT: the ranks must exit
# together, each unwinding its own state). LAUNCHER (environment): a command line put
# before TUBERFLOW, e.g. "mpirun -np 2".
set -u
want=${EXPECTED_EXIT:-2}
exe=$1 cmd=$2 out=$3 expected=$4
shift 4
rm -rf "$out"
read -r -a launcher <<< "${LAUNCHER:-}"
err=$("${launcher[@]}" "$exe" "$cmd" "$@" --output "$out" 2>&1 >/dev/null)
rc=$?
echo "exit code $rc; message: $err"
[ $rc -eq "$want" ] || { echo "FAIL: expected exit code $want"; exit 1; }
grep -qF -- "$expected" <<<"$err" || { echo "FAIL: message lacks '$expected'"; exit 1; }
[ ! -e "$out" ] || { echo "FAIL: output $out was created"; exit 1; }
if [ -n "${UNEXPECTED:-}" ] && grep -qF -- "$UNEXPECTED" <<<"$err"; then
  echo "FAIL: message contains '$UNEXPECTED'"; exit 1
fi
echo "PASS"
