#!/bin/sh
# Install the Debian packages vibrochute needs, once. Does nothing when all are present;
# otherwise runs apt-get update and apt-get install (as root, or through sudo).
set -eu
PACKAGES="liggghts openmpi-bin libopenmpi-dev libvtk9-dev libeigen3-dev libcli11-dev \
libgtest-dev nlohmann-json3-dev zlib1g-dev cmake make g++ python3 gnuplot-nox clang-format coreutils python3-numpy time lammps liggghts-doc"

missing=""
for p in $PACKAGES; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
        missing="$missing $p"
    fi
done
[ -z "$missing" ] && exit 0

echo "install-deps: installing:$missing" >&2
if [ "$(id -u)" -eq 0 ]; then SUDO=""; else SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update
# shellcheck disable=SC2086
$SUDO apt-get install -y --no-install-recommends $missing
