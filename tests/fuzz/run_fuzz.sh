#!/usr/bin/env bash
# usage: run_fuzz.sh BUILD_DIR [RUNS_SCALE]
# Builds the libFuzzer harnesses of tuberflow's readers (this folder's CMakeLists.txt: clang,
# ASan + UBSan, ccache if present) in BUILD_DIR and runs each from its seed corpus (corpus/<reader>)
# for a fixed number of executions with a fixed seed, so a run is reproducible (the same inputs in
# CI as here). Passes when no harness finds a crash, a sanitizer error, a leak, a timeout (10 s)
# or an out-of-memory (8 GB); prints the executions and the corpus each reached. Findings are
# written to BUILD_DIR/findings/ (reproduce: BUILD_DIR/fuzz_<reader> FILE).
# HDF5 is not instrumented: leaks inside it are suppressed (lsan.supp), and huge allocations it
# makes for a corrupt file return null as without sanitizers (allocator_may_return_null).
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=$1 scale=${2:-1}
fail() { echo "FAIL: $*"; exit 1; }
command -v clang++ > /dev/null || fail "clang++ is missing (apt-get install clang libclang-rt-14-dev; .ci/install-deps.sh does)"
launcher=()
command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
CC=clang CXX=clang++ cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo "${launcher[@]}" > "$build.configure.log" 2>&1 ||
  { cat "$build.configure.log"; fail "configure"; }
cmake --build "$build" -j2 > "$build.build.log" 2>&1 || { tail -n 30 "$build.build.log"; fail "build"; }
export ASAN_OPTIONS=allocator_may_return_null=1:detect_leaks=1
export LSAN_OPTIONS=suppressions=$here/lsan.supp
mkdir -p "$build/findings"
status=0
# executions per reader (about 5-20 s each on one core)
for spec in prm:20000 csv:20000 stl:40000 checkpoint:8000; do
  reader=${spec%%:*} runs=$((${spec#*:} * scale))
  work=$build/corpus_$reader
  rm -rf "$work" && mkdir -p "$work"
  log=$build/fuzz_$reader.log
  ( cd "$build/findings" && "$build/fuzz_$reader" -seed=1 -runs=$runs -timeout=10 -rss_limit_mb=8192 \
      -malloc_limit_mb=8192 "$work" "$here/corpus/$reader" ) > "$log" 2>&1
  rc=$?
  done_line=$(grep -m1 "^Done" "$log")
  if [ $rc -ne 0 ]; then
    status=1
    echo "FAIL  fuzz_$reader (exit $rc): $(grep -m1 -E 'ERROR|SUMMARY' "$log"); see $log and $build/findings/"
  else
    echo "ok    fuzz_$reader: ${done_line:-no summary}, corpus $(ls "$work" | wc -l) inputs"
  fi
done
exit $status
