#!/usr/bin/env bash
# Installs the Debian 12 packages krajina needs to build, test and run.
# Idempotent: packages already present are skipped. Uses sudo when not root.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libsdl2-dev libepoxy-dev libegl-dev libgl-dev libgl1-mesa-dri libegl-mesa0
  libglm-dev libstb-dev libimgui-dev libcli11-dev libtomlplusplus-dev
  nlohmann-json3-dev libfmt-dev libspdlog-dev libmeshoptimizer-dev
  libspng-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  xvfb xauth
  python3-matplotlib python3-skimage  # krajina lab: plots and image metrics (scripts/lab/report.py)
)
# GDAL is optional at build time but installed by default (GeoTIFF and other DEM rasters).
if [ "${KRAJINA_WITH_GDAL:-1}" = "1" ]; then
  packages+=(libgdal-dev)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
