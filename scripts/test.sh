#!/usr/bin/env bash
# Sets up (apt), builds with warnings as errors, runs every test (but the label "full": the 100,000-target
# supervisor property run, `ctest -L full`), then runs each benchmark binary once briefly as a smoke
# test. Exits non-zero on any failure. Usage: scripts/test.sh [build-dir]
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
scripts/setup-deps.sh
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DTELEGRASP_WERROR=ON
cmake --build "$build" -j2
ctest --test-dir "$build" -j2 --output-on-failure -LE full
for b in "$build"/bench/*_bench; do
  echo "== smoke: $b"
  TELEGRASP_SERVICE_BENCH_S=2 "$b" --benchmark_min_time=0.01 >/dev/null
done
echo "all tests passed"
