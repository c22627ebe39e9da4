#!/usr/bin/env bash
# build-ompl2.sh: builds OMPL 2.0.2 (library only) from the shared peers tarball into PREFIX, for the
# ompl-strrt peer planner (ST-RRT* exists only from OMPL 1.6; Debian ships 1.5.2). A measurement aid:
# not a dependency of mortonplan, not run by setup.sh or CI. docs/ompl-peer.md says how to configure
# mortonplan against the result.
#   scripts/build-ompl2.sh [PREFIX]     default PREFIX: build/ompl2/prefix (inside the ignored build/)
# Tarball: $MORTONPLAN_SHARED/peers/ompl-2.0.2.tar.gz when MORTONPLAN_SHARED is set, else
#   ../shared/peers/ompl-2.0.2.tar.gz relative to the repository root.
# Idempotent: does nothing when PREFIX already holds the installed CMake config of OMPL 2.0.2.
# Environment: JOBS (default nproc), OMPL2_BUILD_DIR (default build/ompl2/build).
# Exit status: 0 built or already there, 2 bad input (missing tarball, bad arguments), else the failing step's.
set -euo pipefail
cd "$(dirname "$0")/.."
root="$(pwd)"
version=2.0.2
if (($# > 1)); then echo "build-ompl2.sh: expected at most one argument PREFIX, got $#" >&2; exit 2; fi
prefix="${1:-build/ompl2/prefix}"
case "$prefix" in /*) ;; *) prefix="$root/$prefix" ;; esac

config="$prefix/share/ompl/cmake/omplConfigVersion.cmake"
if [ -f "$config" ] && grep -q "PACKAGE_VERSION \"$version\"" "$config"; then
  echo "build-ompl2.sh: OMPL $version already installed in $prefix (remove it to rebuild)"
  exit 0
fi

if [ -n "${MORTONPLAN_SHARED:-}" ]; then
  tarball="$MORTONPLAN_SHARED/peers/ompl-$version.tar.gz"
else
  tarball="$root/../shared/peers/ompl-$version.tar.gz"
fi
if [ ! -f "$tarball" ]; then
  echo "build-ompl2.sh: missing tarball $tarball (set MORTONPLAN_SHARED to the folder that holds peers/)" >&2
  exit 2
fi

# OMPL's own dependencies (Boost serialization + program_options are required by its CMake; filesystem
# and system by its headers and tools), installed from Debian only when missing, as setup.sh does.
packages=(build-essential cmake pkg-config libboost-serialization-dev libboost-program-options-dev
  libboost-filesystem-dev libboost-system-dev libeigen3-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "build-ompl2.sh: installing ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then sudo=sudo; else sudo=; fi
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

work="${OMPL2_BUILD_DIR:-build/ompl2/build}"
case "$work" in /*) ;; *) work="$root/$work" ;; esac
jobs="${JOBS:-$(nproc)}"
start=$SECONDS
rm -rf "$work/src"
mkdir -p "$work/src"
tar -xzf "$tarball" -C "$work/src"
src="$work/src/ompl-$version"
cmake -S "$src" -B "$work/obj" -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX="$prefix" \
  -DOMPL_BUILD_PYTHON_BINDINGS=OFF -DOMPL_BUILD_DEMOS=OFF -DOMPL_BUILD_TESTS=OFF -DOMPL_BUILD_VAMP=OFF >/dev/null
cmake --build "$work/obj" --target ompl -j "$jobs"
cmake --install "$work/obj" >/dev/null
echo "build-ompl2.sh: OMPL $version installed in $prefix ($((SECONDS - start)) s)"
