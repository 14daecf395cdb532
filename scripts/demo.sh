#!/usr/bin/env bash
# Sets up (apt), builds, and runs the main job on its embedded default: today the kinematics tour of the
# bundled hands (later issues grow it into the simulated teleoperation demo). Extra arguments go to telegrasp.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2 --target telegrasp
exec build/src/telegrasp "$@"
