#!/usr/bin/env bash
# Installs every Debian package kfgi needs, as root, without prompts.
# Does nothing (and touches no package index) when all are already installed.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build git pkg-config
  clang-19 clang-format-19 clang-tidy-19 libclang-19-dev libclang-cpp19-dev llvm-19-dev libclang-rt-19-dev
  libeigen3-dev libyaml-cpp-dev libsqlite3-dev sqlite3 libgtest-dev
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev nlohmann-json3-dev libcli11-dev
  libnanoflann-dev
  parallel openssh-client openssh-server gnuplot-nox patch util-linux time python3 valgrind
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ "${#missing[@]}" -eq 0 ]; then
  [ "${1:-}" = "--quiet" ] || echo "deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "deps: missing packages: ${missing[*]}" >&2
  echo "deps: run as root (or: sudo $0) to install them" >&2
  exit 1
fi

echo "deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
