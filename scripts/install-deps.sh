#!/usr/bin/env bash
# Installs every Debian 12 package scenemark needs to build, test and run. Needs root (or sudo).
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config ccache mold clang
  libeigen3-dev libopenmesh-dev libopencv-dev libceres-dev libtbb-dev libpng-dev libjpeg62-turbo-dev
  capnproto libcapnp-dev libzstd-dev libxxhash-dev
  nlohmann-json3-dev libpugixml-dev libcli11-dev doctest-dev
  # the documentation tests (scripts/doc_test.py, spec/docs.md) and the default author (CLI-80)
  python3 git
  # the desktop app (app/) and its tests under Xvfb with Mesa's software renderer
  libwxgtk3.2-dev libepoxy-dev xvfb xauth mesa-utils libgl1-mesa-dri imagemagick
  # the dataset tests start a single-node Slurm cluster (spec/dataset.md, DS-33)
  munge slurmctld slurmd slurm-client
  # the Python module (python/, docs/python.md), its tests, and its pip install into a venv
  pybind11-dev python3-dev python3-numpy python3-pytest python3-venv python3-pip python3-setuptools python3-wheel
)
sudo_if_needed() { if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi; }
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo_if_needed apt-get update
  DEBIAN_FRONTEND=noninteractive sudo_if_needed apt-get install -y --no-install-recommends "${missing[@]}"
fi
