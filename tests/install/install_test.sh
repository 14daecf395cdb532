#!/usr/bin/env bash
# Installs the build tree into a fresh prefix, moves the prefix (it must be relocatable), checks what
# was installed, builds a consumer project against it and runs both the consumer and the installed CLI
# with no source tree path and no environment variable to find their data.
# Usage: install_test.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
build="$1" src="$2" work="$3"
rm -rf "$work"
mkdir -p "$work"
fail() { echo "install_test: FAIL: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$work/first" >"$work/install.log"
mv "$work/first" "$work/prefix"   # relocated: nothing may point at the first prefix
p="$work/prefix"
unset TELEGRASP_ROBOTS_DIR TELEGRASP_REGRESS_GOLDEN

# What is installed.
[ -x "$p/bin/telegrasp" ] || fail "no bin/telegrasp"
[ -f "$p/lib/cmake/telegrasp/telegraspConfig.cmake" ] || fail "no telegraspConfig.cmake"
[ -f "$p/share/telegrasp/robots/robotiq_3f/actuation.yaml" ] || fail "no bundled robots"
[ -f "$p/share/telegrasp/regress/golden.json" ] || fail "no regression golden results"
[ -d "$p/share/telegrasp/planners" ] || fail "no planner data"
for m in util model kinematics geometry operator intent mapping collision planning driver pipeline sim feedback session runtime analysis regress yaml; do
  [ -f "$p/lib/libtelegrasp_$m.a" ] || fail "no library telegrasp_$m"
  [ -d "$p/include/telegrasp/$m" ] || fail "no headers for $m"
done
if grep -rlE '#include *[<"](btBullet|Bullet|LinearMath|BulletCollision|BulletDynamics|ompl/|pybind11)' "$p/include"; then
  fail "an installed header includes Bullet, OMPL or pybind11"
fi
if find "$p/include" -name 'session_recorder.hpp' | grep -q .; then fail "a private header was installed"; fi
if grep -rq "$work/first" "$p/lib/cmake/telegrasp"; then fail "the CMake package names its install prefix"; fi

# A consumer project: find_package + telegrasp::planning, and every header compiled alone.
cmake -S "$src/tests/install/consumer" -B "$work/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$p" >"$work/consumer-configure.log" \
  || { cat "$work/consumer-configure.log"; fail "the consumer does not configure"; }
cmake --build "$work/consumer" -j2 >"$work/consumer-build.log" 2>&1 || { tail -50 "$work/consumer-build.log"; fail "the consumer does not build"; }
"$work/consumer/consumer" || fail "the consumer failed"

# The installed CLI finds its robots beside its executable.
out="$("$p/bin/telegrasp" robots --json)"
dir="$(printf '%s' "$out" | sed -n 's/^ *"dir": *"\(.*\)",\{0,1\}$/\1/p')"
[ -n "$dir" ] || fail "telegrasp robots --json names no directory"
[ "$(realpath "$dir")" = "$(realpath "$p/share/telegrasp/robots")" ] || fail "the installed telegrasp read its robots from $dir"
for hand in robotiq_3f schunk_svh human_hand haptic_3f; do
  printf '%s' "$out" | grep -q "\"name\": \"$hand\"" || fail "the installed telegrasp does not list $hand"
done
"$p/bin/telegrasp" check --robot robotiq_3f --json >/dev/null || fail "the installed telegrasp check failed"
echo "install_test: ok"
