#!/bin/sh
# Installs Augur's build and run dependencies from Debian 12 packages.
# Run as root (or with sudo available). Installs only what is missing.
set -eu
PKGS="build-essential cmake ninja-build pkg-config git
 libbullet-dev libbullet-extras-dev libeigen3-dev libassimp-dev
 libhdf5-dev libyaml-cpp-dev libgtest-dev googletest
 libocct-data-exchange-dev libocct-modeling-algorithms-dev libocct-foundation-dev libtbb-dev
 python3 python3-dev pybind11-dev python3-matplotlib python3-h5py python3-numpy lammps liggghts
 clang libclang-rt-14-dev"
missing=""
for p in $PKGS; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
if [ -z "$missing" ]; then echo "install-deps: all dependencies present"; exit 0; fi
echo "install-deps: installing$missing"
SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends $missing
