#!/usr/bin/env bash
# usage: fem_threads.sh PROBE PLUGIN.so
# One OpenMP thread per MPI rank in a coupled run (coupling/fem_plugin_loader.cc): the plugin
# brings libgomp (with SuiteSparse), which reads its thread limit when it is loaded, so the
# loader sets OMP_THREAD_LIMIT before dlopen unless the user set it. The probe loads the plugin
# the same way and prints the limit libgomp read (omp_get_thread_limit). Expected: 1 without
# OpenMP settings (libgomp's own default is no limit, 2147483647: a loader that set nothing
# fails here), the first level of OMP_NUM_THREADS if it is set (3; "2,1" -> 2), and the user's
# OMP_THREAD_LIMIT untouched (4).
set -euo pipefail
probe=$1 plugin=$2
check() { # check EXPECTED [ENV=V ...]
  local expected=$1; shift
  local got
  got=$(env -u OMP_NUM_THREADS -u OMP_THREAD_LIMIT "$@" "$probe" "$plugin")
  echo "fem_threads: ${*:-(no OpenMP settings)} -> thread limit $got (expected $expected)"
  [ "$got" = "$expected" ] || { echo "FAIL"; exit 1; }
}
check 1
check 3 OMP_NUM_THREADS=3
check 2 OMP_NUM_THREADS=2,1
check 1 OMP_NUM_THREADS=0
check 4 OMP_THREAD_LIMIT=4
check 4 OMP_THREAD_LIMIT=4 OMP_NUM_THREADS=1
