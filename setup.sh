#!/usr/bin/env bash
# Installs the Debian 12 packages ipem needs to build, test and benchmark.
# Idempotent: when every package is already installed it touches nothing.
# Run as root (apt-get). Usage: bash setup.sh
set -euo pipefail

packages=(
  build-essential   # g++ 12 and make
  cmake             # 3.25: configure, build, test and workflow presets
  ninja-build
  git
  pkg-config
  libboost-dev      # Boost.DLL (header-only, used with BOOST_DLL_USE_STD_FS)
  libboost-graph-dev
  libboost-program-options-dev  # the ipem command line
  libtbb-dev        # oneTBB
  libspdlog-dev     # pulls libfmt-dev
  nlohmann-json3-dev  # JSON lines: run traces, the external-process effector
  libgtest-dev
  libgmock-dev
  libbenchmark-dev  # Google Benchmark, for bench/
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "setup.sh: installing ${missing[*]}" >&2
if [ "$(id -u)" -ne 0 ]; then
  echo "setup.sh: these Debian packages are missing and installing them needs root: ${missing[*]}" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y -q --no-install-recommends "${missing[@]}"
