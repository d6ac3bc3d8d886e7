#!/usr/bin/env bash
# Sets up and runs the whole test suite: installs missing Debian packages, builds with the ci preset (warnings are
# errors) and runs ctest. CI runs exactly this (.ci/run). KRAJINA_PRESET=asan-ubsan runs it under sanitizers.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
preset=${KRAJINA_PRESET:-ci}
"$root/scripts/install-deps.sh"
cmake --preset "$preset" -S "$root" >/dev/null
cmake --build "$root/build/$preset" -j"$(nproc)"
cd "$root"
ctest --preset "$preset" -j"$(nproc)"
