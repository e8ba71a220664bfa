#!/usr/bin/env bash
# Installs the Debian packages coba needs (only those missing), then configures
# and builds it.
#   scripts/setup.sh [--build-dir DIR] [--build-type TYPE] [--sanitize] [--no-build]
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="$root/build"
build_type=Release
sanitize=OFF
do_build=1
while [ $# -gt 0 ]; do
  case "$1" in
    --build-dir) build_dir="$2"; shift 2 ;;
    --build-type) build_type="$2"; shift 2 ;;
    --sanitize) sanitize=ON; shift ;;
    --no-build) do_build=0; shift ;;
    *) echo "setup.sh: unknown option $1" >&2; exit 2 ;;
  esac
done

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libsuitesparse-dev coinor-libipopt-dev libnlopt-cxx-dev libnlopt-dev
  coinor-libcbc-dev coinor-libclp-dev coinor-libcgl-dev coinor-libosi-dev coinor-libcoinutils-dev
  libgtest-dev libgmock-dev googletest librapidcheck-dev libbenchmark-dev
  nlohmann-json3-dev libcli11-dev libfmt-dev
  hyperfine python3-jsonschema gnuplot-nox parallel
  clang libclang-rt-14-dev
  pybind11-dev python3-pybind11 python3-dev python3-pytest python3-hypothesis python3-distributed
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup.sh: installing ${missing[*]}"
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

if [ "$do_build" -eq 1 ]; then
  jobs="$(nproc 2>/dev/null || echo 2)"
  cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE="$build_type" -DCOBA_SANITIZE="$sanitize" \
    $([ "$sanitize" = ON ] && echo "-DCOBA_BUILD_BENCH=OFF") >/dev/null
  cmake --build "$build_dir" -j "$jobs"
fi
