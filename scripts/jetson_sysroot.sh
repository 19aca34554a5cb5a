#!/usr/bin/env bash
# Makes the arm64 sysroot the `jetson` preset cross-builds against: Debian 12's arm64 libraries
# and headers (what the Jetson tier links: OpenCV, Eigen, yaml-cpp, libserialport, spdlog, Cyclone
# DDS, OpenSSL, Boost, GoogleTest ...), extracted by mmdebstrap from this machine's own Debian
# archive.
# Multiarch cannot do it: libopencv-dev:arm64 and libopencv-dev:amd64 are not co-installable.
#
#   usage: jetson_sysroot.sh [dir]   (default build/sysroot/arm64; CYCLOPS_JETSON_SYSROOT too)
#
# Cached: a sysroot whose stamp names the same packages and suite is kept as it is. The
# toolchain file (cmake/toolchains/aarch64-linux-gnu.cmake) finds it at the default place.
set -euo pipefail

repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
sysroot=${1:-${CYCLOPS_JETSON_SYSROOT:-$repo_root/build/sysroot/arm64}}

# shellcheck source=scripts/lib/debian_archive.sh
. "$repo_root/scripts/lib/debian_archive.sh"

log() { printf 'jetson-sysroot: %s\n' "$*"; }

packages=(
  libc6-dev libstdc++-12-dev
  libopencv-dev libeigen3-dev libyaml-cpp-dev libserialport-dev libspdlog-dev libcli11-dev
  cyclonedds-dev libssl-dev libcpp-httplib-dev nlohmann-json3-dev libboost-dev
  libgtest-dev libgmock-dev
  libzstd-dev zlib1g-dev
)

codename=$(. /etc/os-release && echo "$VERSION_CODENAME")
# The layout's version: bumped when what is done to the extracted tree changes.
stamp="v3 arm64 $codename ${packages[*]}"
if [ -f "$sysroot/.cyclops-sysroot" ] && [ "$(cat "$sysroot/.cyclops-sysroot")" = "$stamp" ]; then
  log "present in $sysroot"
  exit 0
fi

source_line=$(debian_archive_line deb "$codename")
if [ -z "$source_line" ]; then
  echo "jetson-sysroot: no apt source for Debian '$codename' found in /etc/apt" >&2
  exit 1
fi

log "extracting ${#packages[@]} arm64 packages and their dependencies ($source_line) into $sysroot"
rm -rf "$sysroot.tmp"
mkdir -p "$(dirname "$sysroot")"
include=$(
  IFS=,
  echo "${packages[*]}"
)
mmdebstrap --quiet --variant=extract --architectures=arm64 --include="$include" \
  "$codename" "$sysroot.tmp" "$source_line"

# An extract-only bootstrap runs no maintainer scripts, so update-alternatives never makes the
# BLAS and LAPACK links OpenCV's libraries are linked against; make them as it would.
libdir="$sysroot.tmp/usr/lib/aarch64-linux-gnu"
for lib in blas/libblas.so.3 lapack/liblapack.so.3; do
  if [ -e "$libdir/$lib" ] && [ ! -e "$libdir/$(basename "$lib")" ]; then
    ln -s "$lib" "$libdir/$(basename "$lib")"
  fi
done
# A sysroot is headers and libraries. qemu-aarch64 -L looks a path up in it before the real root,
# so its own /dev (device nodes mmdebstrap made, a ptmx outside any devpts), /tmp and the rest
# would shadow the machine's for every emulated test.
rm -rf "$sysroot.tmp"/{dev,proc,sys,run,tmp,var}

# Absolute links (libc's, some -dev packages') would point into this machine's root; the
# toolchain's --sysroot resolves them only when they are relative.
find "$sysroot.tmp" -type l -lname '/*' | while read -r link; do
  target=$(readlink "$link")
  ln -sfn "$(realpath -m --relative-to="$(dirname "$link")" "$sysroot.tmp$target")" "$link"
done

printf '%s' "$stamp" >"$sysroot.tmp/.cyclops-sysroot"
rm -rf "$sysroot"
mv "$sysroot.tmp" "$sysroot"
log "ready: $sysroot ($(du -sh "$sysroot" | cut -f1))"
