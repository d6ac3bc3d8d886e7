#!/usr/bin/env bash
# Re-renders the golden images of gl/tests/golden_gl_test.cpp into gl/tests/goldens/ (after you have looked at
# what changed: a failing GoldenGLTest writes golden-<name>-actual.png and -diff.png). Uses the ci build.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
preset=${KRAJINA_PRESET:-ci}
cmake --build "$root/build/$preset" -j"$(nproc)" --target krajina_gl_tests
KRAJINA_UPDATE_GOLDENS=1 LP_NUM_THREADS=2 "$root/build/$preset/gl/krajina_gl_tests" --gtest_filter='GoldenGLTest.*'
git -C "$root" status --short gl/tests/goldens
