#!/usr/bin/env bash
# usage: tests/sanitize/run_sanitized_units.sh [BUILD_DIR]      (default: build-sanitize in the source root)
#
# The unit tests under AddressSanitizer + UndefinedBehaviorSanitizer (+ LeakSanitizer): configures
# BUILD_DIR with -DTUBERFLOW_SANITIZE=address,undefined (top-level CMakeLists.txt: every project
# target compiled and linked with -fsanitize=address,undefined -fno-omit-frame-pointer
# -fno-sanitize-recover=all, so a finding aborts its test), builds it and runs, through ctest, the
# tests labelled `unit` and those labelled `coupling`, without the `mpi` ones: the GoogleTest units
# of dem/ (Units.*, BondUnit.*), coupling/ (mapping, rigid fit, setup, plugin loading; the physics
# suite with the test-only FEM part), apps/ (.prm reader, rig geometry, separator, rsm, validate)
# and the command-line unit checks (validate's and the rig's bad input, layering). Exit 0 when all
# pass. LABELS='^verification$' (a ctest -L regex) runs other labels in the same build instead,
# EXCLUDE (a ctest -LE regex, default '^(mpi|fem)$'; empty: none) leaves out others.
#
# Build: Release (-O3, the configuration that runs) plus -g (file:line in the reports) and
# -D_GLIBCXX_ASSERTIONS (bounds checks of std::vector::operator[] and friends inside the capacity,
# which ASan cannot see).
#
# deal.II (fem/, its plugin and the FEM tests) is left out (-DTUBERFLOW_WITH_FEM=OFF): deal.II
# itself is a prebuilt, uninstrumented library, so ASan would check only our thin layer over it,
# and that layer is the heaviest part of the build by far (tests/sanitize/README.md has the
# numbers); none of the tests run here needs it.
#
# Not part of the default ctest suite (its time budget): a developer runs it, CI may later.
# Open MPI, hwloc, PMIx, libevent and HDF5 keep allocations from MPI_Init/H5open to the exit; those
# leaks are suppressed by library (lsan.supp beside this script), never for project code.
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
src=$(cd "$here/../.." && pwd)
build=${1:-$src/build-sanitize}
labels=${LABELS:-^(unit|coupling)$}
exclude=${EXCLUDE-^(mpi|fem)$}
jobs=${JOBS:-2}
fail() { echo "FAIL: $*"; exit 1; }
launcher=()
command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)

# The sanitizers' run-time options, also for the test discovery at build time (gtest_discover_tests
# runs every test executable once, MPI_Init included). fast_unwind_on_malloc=0: allocation stacks
# by the DWARF unwinder, because the frame-pointer unwinder stops in the first uninstrumented frame
# and Open MPI's components are dlclose'd before the leak check ("<unknown module>"): only the full
# stack reaches libmpi/libopen-rte and so the suppressions.
export ASAN_OPTIONS=fast_unwind_on_malloc=0:detect_leaks=1:check_initialization_order=1:strict_init_order=1:detect_stack_use_after_return=1:strict_string_checks=1:abort_on_error=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1:report_error_type=1
export LSAN_OPTIONS=suppressions=$here/lsan.supp:print_suppressions=0
# Open MPI: no shared-memory single-copy (CMA needs ptrace rights a container may lack) and no
# warnings about it; singleton runs only.
export OMPI_MCA_btl_vader_single_copy_mechanism=none

mkdir -p "$build"
t0=$(date +%s)
cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS=-g -D_GLIBCXX_ASSERTIONS" \
      -DTUBERFLOW_SANITIZE=address,undefined -DTUBERFLOW_WITH_FEM=OFF "${launcher[@]}" \
      > "$build/configure.log" 2>&1 || { tail -n 30 "$build/configure.log"; fail "configure (see $build/configure.log)"; }
cmake --build "$build" -j"$jobs" > "$build/build.log" 2>&1 ||
  { grep -E -m20 -B2 -A20 "ERROR: (Address|Leak)Sanitizer|runtime error|error:" "$build/build.log"; fail "build (see $build/build.log)"; }
t1=$(date +%s)
echo "build: $((t1 - t0)) s ($build/build.log)"

ctest --test-dir "$build" -L "$labels" ${exclude:+-LE "$exclude"} -j"$jobs" --output-on-failure \
      --timeout 900 > "$build/ctest.log" 2>&1
rc=$?
t2=$(date +%s)
grep -E "tests passed|tests failed|Total Test time" "$build/ctest.log"
echo "run: $((t2 - t1)) s ($build/ctest.log)"
if [ $rc -ne 0 ]; then
  sed -n '/The following tests FAILED/,$p' "$build/ctest.log"
  grep -E -m20 "SUMMARY: (Address|Undefined|Leak)Sanitizer|runtime error:" "$build/ctest.log"
  fail "sanitized tests, labels $labels (see $build/ctest.log)"
fi
echo "ok: sanitized tests, labels $labels"
