#!/usr/bin/env bash
# Installs every build and test dependency of telegrasp on Debian 12 (bookworm) with apt.
# Safe to re-run: apt-get skips what is already installed. Needs root (or sudo).
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config git
  libeigen3-dev                      # linear algebra
  liburdfdom-dev liburdfdom-headers-dev libtinyxml2-dev   # URDF parsing
  libassimp-dev                      # STL/DAE/OBJ meshes in users' URDFs
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev          # project files, JSON output, command line
  libfcl-dev libccd-dev liboctomap-dev                     # collision (FCL 0.7 + libccd)
  libompl-dev                        # motion planning (OMPL 1.5)
  libbullet-dev                      # physics (Bullet 3.24)
  libqhull-dev                       # convex hulls for the grasp-quality metric (qhull 2020.2)
  libmodbus-dev                      # Robotiq 3F over Modbus TCP and RTU
  libsodium-dev                      # authenticated UDP link to a remote operator station
  zlib1g-dev                         # CRC-32 of the session log's records
  libgtest-dev libgmock-dev libbenchmark-dev               # tests and benchmarks
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "setup-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
