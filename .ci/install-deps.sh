#!/usr/bin/env bash
# Installs tuberflow's build and test dependencies from Debian 12 packages (run as root).
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
# libsuitesparse-dev (CHOLMOD, fem/sparse_cholesky.h) and slepc-dev (fem/modal_model.h) also come
# with libdeal.ii-dev; listed because fem/ uses them directly. clang and its sanitizer/libFuzzer
# runtime build the fuzz harnesses of the readers (tests/fuzz/).
apt-get install -y -q cmake g++ make ccache libdeal.ii-dev libeigen3-dev libhdf5-openmpi-dev \
  libboost-math-dev libmetis-dev nlohmann-json3-dev openmpi-bin libgtest-dev python3-matplotlib python3-numpy \
  libsuitesparse-dev slepc-dev clang libclang-rt-14-dev
