#!/usr/bin/env bash
# Installs the Debian packages terrain_speed_arbiter needs to build, test, benchmark and run.
# Idempotent: when every package is present it only checks and exits. Works as root or through sudo.
#   scripts/install_deps.sh            the packages of `make build`, `make test` and the rest
#   scripts/install_deps.sh cluster    those of `make test-cluster` only: Slurm, MUNGE, GNU parallel
set -euo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH

packages=(
  # build tools and ROS 1 (Debian's own packaging, no /opt/ros)
  build-essential cmake catkin catkin-lint python3-catkin-pkg ros-core-dev
  ros-message-generation ros-message-runtime
  # messages used by the node (C++ headers and Python modules for rostest scripts)
  libstd-msgs-dev libgeometry-msgs-dev libsensor-msgs-dev libnav-msgs-dev libvisualization-msgs-dev
  libdiagnostic-msgs-dev python3-std-msgs python3-geometry-msgs python3-sensor-msgs python3-nav-msgs
  python3-visualization-msgs python3-diagnostic-msgs python3-tf2-msgs
  # ROS libraries and tools
  libtf2-ros-dev libtf2-geometry-msgs-dev libtf2-eigen-dev libdiagnostic-updater-dev librosbag-dev
  python3-rostest python3-roslaunch python3-rosbag python3-rostopic python3-rosnode python3-rosservice
  python3-rosmsg python3-rosparam rosbash libdynamic-reconfigure-config-init-mutex-dev python3-dynamic-reconfigure
  # terrain and maths libraries
  libpcl-dev libpcl-conversions-dev liboctomap-dev libeigen3-dev libyaml-cpp-dev
  # tests, benchmarks, the independent dynamics engine and the sanitizer/fuzzer toolchain
  libgtest-dev libgmock-dev libbenchmark-dev libmujoco-dev clang libclang-rt-14-dev
  # RViz headless (the shipped view, its screenshot and its test)
  rviz xvfb imagemagick
  # scripts (plots, data generation, symbolic code generation)
  python3-numpy python3-matplotlib python3-yaml python3-sympy
)

if [ "${1-}" = cluster ]; then
  # a private single-node Slurm (scripts/private_slurm.sh) and GNU parallel for the sharded database build
  packages=(slurm-wlm munge parallel)
elif [ $# -gt 0 ]; then
  echo "install_deps: unknown group '$1' (known: cluster)" >&2
  exit 2
fi

missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} Debian packages present"
  exit 0
fi

if [ "$(id -u)" -eq 0 ]; then
  as_root=()
elif command -v sudo >/dev/null 2>&1; then
  as_root=(sudo)
else
  echo "install_deps: missing packages (${missing[*]}) and neither root nor sudo is available" >&2
  exit 1
fi

echo "install_deps: installing ${#missing[@]} missing packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${as_root[@]}" apt-get update -qq
"${as_root[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install_deps: done"
