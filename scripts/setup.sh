#!/usr/bin/env bash
# Installs what uwbsim needs from Debian 12's packages, only when missing. Idempotent.
# Usage: scripts/setup.sh [--with-bench]   (--with-bench adds PyTorch and SciPy for the peer benchmarks)
set -euo pipefail

packages=(
  cmake g++ make pkg-config
  libbullet-dev libeigen3-dev liburdfdom-dev libceres-dev libosmesa6-dev
  libgtest-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libstb-dev
  libzstd-dev liblz4-dev  # MCAP chunk compression (io/)
  libssl-dev  # OpenSSL's libcrypto: SHA-256 content hashes of training data (model/)
  libonnx-dev  # ONNX's own protobuf messages (onnx-ml.pb.h, libonnx_proto): `uwbsim export --format onnx` (model/)
  libprotobuf-dev  # protobuf's headers and library, which libonnx_proto's messages are built on (model/)
  python3-onnx  # onnx.checker and numpy_helper: tests/onnx/check_onnx.py checks the exported graph
  ffmpeg gnuplot-nox fonts-dejavu-core
  parallel  # GNU parallel: the sharded-dataset test runs its shards through it
  # Slurm and munge: tests/sharding/slurm_shards_test.sh runs a private single-node cluster of its own
  # (own munge key and socket, own slurm.conf, state and free ports in a temp folder). The packages'
  # services do not get in its way: in a container policy-rc.d keeps them from starting; under systemd
  # munge.service uses /run/munge and the system key, and slurmd/slurmctld.service start only when
  # /etc/slurm/slurm.conf exists (the packages install none).
  slurm-wlm munge
  python3 python3-numpy
  # The Python module (python/): pybind11 against Debian's Python; pytest runs its tests, pandas its
  # DataFrame side of them; venv, setuptools and wheel (setuptools 66 builds wheels with it) the
  # `pip install --no-build-isolation .` test.
  pybind11-dev python3-dev python3-pytest python3-pandas python3-venv python3-setuptools python3-wheel
  # examples/train_on_synthetic.py (and its test): scikit-learn and matplotlib
  python3-sklearn python3-matplotlib
  # ROS 2's build tools and IDL generators, which Debian 12 packages without ROS 2 itself: tests/mcap_js/
  # rosidl_test.sh parses bags' definitions with python3-rosidl; tests/ros2/colcon_build_test.sh builds
  # io/ros2/uwbsim_msgs with colcon, ament_cmake and the C/C++ generators of rosidl-core.
  python3-rosidl rosidl-core ament-cmake python3-ament-package
  colcon python3-colcon-cmake python3-colcon-ros python3-colcon-recursive-crawl python3-colcon-package-selection
  python3-colcon-library-path python3-colcon-bash python3-colcon-output python3-colcon-parallel-executor
  python3-colcon-package-information
)
if [[ "${1:-}" == "--with-bench" ]]; then
  packages+=(python3-torch python3-scipy)
fi

# Node.js and npm run the real-client bag tests (tests/mcap_js: the official MCAP reader). A machine that
# already has a node (this image's Node.js 20 ships its own npm, which conflicts with Debian's npm
# package) keeps it; Debian's nodejs and npm are installed only where node is missing.
if ! command -v node > /dev/null; then
  packages+=(nodejs npm)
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
