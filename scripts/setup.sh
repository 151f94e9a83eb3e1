#!/usr/bin/env bash
# Installs what uwbsim needs from Debian 12's packages, only when missing. Idempotent.
# Usage: scripts/setup.sh [--with-bench]   (--with-bench adds PyTorch and SciPy for the peer benchmarks)
set -euo pipefail

packages=(
  cmake g++ make pkg-config
  libbullet-dev libeigen3-dev liburdfdom-dev libceres-dev libosmesa6-dev
  libgtest-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libstb-dev
  ffmpeg gnuplot-nox fonts-dejavu-core
  parallel  # GNU parallel: the sharded-dataset test runs its shards through it
  python3 python3-numpy
)
if [[ "${1:-}" == "--with-bench" ]]; then
  packages+=(python3-torch python3-scipy python3-sklearn)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "setup: all ${#packages[@]} packages already installed"
  exit 0
fi

sudo=""
if [[ $(id -u) -ne 0 ]]; then sudo="sudo"; fi
echo "setup: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
