#!/usr/bin/env bash
# Sets up (apt), builds, and runs the main job on its embedded default: `telegrasp run` — the teleoperation
# service with a simulated operator and the Bullet-simulated Robotiq 3F for about a minute, then its
# summary; the session log lands in the current directory. Extra arguments go to `telegrasp run`.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2 --target telegrasp
exec build/src/telegrasp run "$@"
