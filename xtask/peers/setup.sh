#!/usr/bin/env bash
# Peer implementations for `cargo xtask bench` (and for generating fixtures
# offline): a virtualenv with Pinocchio (pip package "pin"), MuJoCo, the
# Robotics Toolbox for Python, padasip and example-robot-data, and the
# Pinocchio timing harness built from pinocchio_bench.cpp (header-only
# Pinocchio, -O3 -march=native). Never needed by the build, the tests or CI.
#
# Usage: bash xtask/peers/setup.sh [all|harness|count]
#   all      (default) create/update the virtualenv, then build the harness
#   harness  only (re)build the harness in an existing virtualenv
#   count    build armctl_pinocchio_count: the same harness with
#            -march=x86-64-v3 (AVX2) instead of native, for instruction counts
#            under valgrind, which rejects AVX-512 code
# Location: $ARMCTL_PEERS, else $XDG_CACHE_HOME/armctl-peers, else
# ~/.cache/armctl-peers. The C++ build takes ~3 min on a quiet 2-core machine.
#
# Adapted from the project's original peer set-up script (2026-12): same
# packages and compiler flags; the harness gained a --count mode and a
# minimum per kernel, and is installed as armctl_pinocchio_bench with a copy
# of its source, so `cargo xtask bench` can tell when it is stale.
set -euo pipefail
PEERS=${ARMCTL_PEERS:-${XDG_CACHE_HOME:-$HOME/.cache}/armctl-peers}
HERE=$(cd "$(dirname "$0")" && pwd)
MODE=${1:-all}
if [ "$MODE" = all ]; then
  [ -x "$PEERS/bin/python" ] || python3 -m venv "$PEERS"
  "$PEERS/bin/pip" install -q pin mujoco roboticstoolbox-python padasip example-robot-data cmeel-eigen
elif [ "$MODE" != harness ] && [ "$MODE" != count ]; then
  echo "usage: setup.sh [all|harness|count]" >&2
  exit 2
fi
[ -x "$PEERS/bin/python" ] || { echo "no virtualenv at $PEERS (run: setup.sh all)" >&2; exit 1; }
P=$("$PEERS/bin/python" -c 'import cmeel,os;print(os.path.normpath(os.path.join(os.path.dirname(cmeel.__file__),"..","cmeel.prefix")))')
D="-DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12"
if [ "$MODE" = count ]; then
  g++ -O3 -march=x86-64-v3 -DNDEBUG -std=c++17 -w $D -I"$P/include" -I"$P/include/eigen3" "$HERE/pinocchio_bench.cpp" -o "$PEERS/armctl_pinocchio_count"
  echo "built $PEERS/armctl_pinocchio_count (-O3 -march=x86-64-v3)"
  exit 0
fi
FLAGS="-O3 -march=native -DNDEBUG -std=c++17"
g++ $FLAGS -w $D -I"$P/include" -I"$P/include/eigen3" "$HERE/pinocchio_bench.cpp" -o "$PEERS/armctl_pinocchio_bench.tmp"
mv "$PEERS/armctl_pinocchio_bench.tmp" "$PEERS/armctl_pinocchio_bench"
cp "$HERE/pinocchio_bench.cpp" "$PEERS/armctl_pinocchio_bench.cpp"
echo "g++ $(g++ -dumpfullversion) $FLAGS; pinocchio $("$PEERS/bin/python" -c 'import pinocchio; print(pinocchio.__version__)')" > "$PEERS/armctl_pinocchio_bench.info"
echo "peers ready in $PEERS: $(cat "$PEERS/armctl_pinocchio_bench.info")"
