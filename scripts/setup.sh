#!/usr/bin/env bash
# Installs every package the tool needs (Debian 12), then configures and builds it in build/.
# Run as root (or with sudo available). Safe to run again: apt and cmake skip what is done.
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  g++ cmake make                      # compiler and build
  trilinos-all-dev                    # LOCA/NOX continuation, Sacado AD, Teuchos (Trilinos 13.2)
  libscotch-dev libptscotch-dev       # libraries NOX's CMake targets link against
  libopenmpi-dev openmpi-bin          # MPI (Trilinos is built with it); mpirun spreads a scene's cases
  libeigen3-dev                       # dense and sparse linear algebra
  libopenblas-pthread-dev liblapacke-dev  # dense LU through LAPACKE into OpenBLAS (CMakeLists.txt)
  libsuitesparse-dev                  # sparse LU (UMFPACK)
  libyaml-cpp-dev                     # scene files
  nlohmann-json3-dev                  # summary.json
  libcli11-dev                        # command line
  libgtest-dev                        # tests
  libbenchmark-dev                    # bench/
  gnuplot-nox fonts-dejavu-core       # pictures
)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DNEUTRAL_BUILD_TESTS=ON > build-configure.log 2>&1 || { cat build-configure.log; exit 1; }
cmake --build build -j2
