#!/usr/bin/env bash
# Sets up and runs krajina on the built-in landscape: installs missing Debian packages, builds a release build and
# opens the viewer — or, with no display, renders the default view to krajina.png. Extra arguments go to krajina.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
cmake --preset release -S "$root" >/dev/null
cmake --build "$root/build/release" -j"$(nproc)"
exec "$root/build/release/krajina" view "$@"
