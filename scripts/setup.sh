#!/usr/bin/env bash
# Installs every Debian 12 package Cyclops needs and fetches the nanopb runtime sources.
#
# Idempotent: packages already installed are not touched, and the nanopb sources are fetched only
# when the matching version is not already unpacked under build/deps/. Nothing is downloaded from
# anywhere but the machine's own Debian mirror, and the system's apt configuration is not modified.
set -euo pipefail

repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
deps_dir="${CYCLOPS_DEPS_DIR:-$repo_root/build/deps}"

packages=(
  # host toolchain and build (ccache: a warm rebuild reuses objects; CMake uses it when present)
  g++ cmake ninja-build pkg-config git ccache
  # fuzzing (libFuzzer, sanitizers) and formatting / static analysis
  clang libclang-rt-14-dev clang-format clang-tidy
  # the dependency-rule check (scripts/check_layers.py), in lint and the dependency_layers test
  python3
  # the Jetson (aarch64) cross build: compiler, the arm64 sysroot's bootstrapper
  # (scripts/jetson_sysroot.sh), user-mode emulation for its tests, `file` to check the programs
  g++-aarch64-linux-gnu mmdebstrap qemu-user file
  # OpenCR cross toolchain (Cortex-M7, newlib-nano)
  gcc-arm-none-eabi binutils-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib
  # firmware in the loop (mps2-an500, Cortex-M7) and flashing the OpenCR over its ROM bootloader
  qemu-system-arm dfu-util
  # firmware link: nanopb generator and headers, protoc for the schema hash
  nanopb libnanopb-dev protobuf-compiler python3-protobuf
  # Jetson side: serial ports, command line, configuration files
  libserialport-dev libcli11-dev libyaml-cpp-dev
  # cyclops-truck: structured logs
  libspdlog-dev
  # the platoon network (proto/platoon.idl, idlc, ddsperf) and cyclops-center's HTTP server
  cyclonedds-dev cyclonedds-tools libcpp-httplib-dev
  # the platoon's credentials: signatures (libcrypto) and the script that makes them
  libssl-dev openssl
  # the dashboard's browser test: headless Chromium through Selenium's WebDriver client
  chromium chromium-driver python3-selenium
  # the field's viewers: MCAP chunks compressed with zstd (and their CRC-32 from zlib), the
  # Foxglove WebSocket server on Boost.Beast (header-only)
  libzstd-dev zlib1g-dev libboost-dev
  # the distributed simulation: network namespaces and veth pairs, loss by nftables, delay by
  # NFQUEUE (iptables-nft's target; the kernel has no netem) and tests/support/net_delay; the
  # script reads the scenario's trucks with PyYAML
  iproute2 nftables iptables libnetfilter-queue-dev python3-yaml
  # cameras, lane detection and the simulator's renderer; geometry
  libopencv-dev libeigen3-dev
  # simulation reports (summary.json)
  nlohmann-json3-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev valgrind
)

as_root() {
  if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi
}

log() { printf 'setup: %s\n' "$*"; }

# shellcheck source=scripts/lib/debian_archive.sh
. "$repo_root/scripts/lib/debian_archive.sh"

install_packages() {
  local missing=() p
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
  done
  if [ ${#missing[@]} -eq 0 ]; then
    log "all ${#packages[@]} Debian packages present"
    return
  fi
  log "installing: ${missing[*]}"
  as_root env DEBIAN_FRONTEND=noninteractive apt-get update -q
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
}

fetch_nanopb_sources() {
  local version upstream dest
  version=$(dpkg-query -W -f='${Version}' nanopb)
  upstream=${version%-*}
  upstream=${upstream#*:}
  dest="$deps_dir/nanopb-$upstream"
  if [ -f "$dest/pb_decode.c" ] && [ -f "$dest/pb_encode.c" ] && [ -f "$dest/pb_common.c" ]; then
    log "nanopb $upstream runtime sources present in $dest"
    return
  fi

  local codename line work
  codename=$(. /etc/os-release && echo "$VERSION_CODENAME")
  line=$(debian_archive_line deb-src "$codename")
  if [ -z "$line" ]; then
    echo "setup: no apt source for Debian '$codename' found in /etc/apt; cannot derive a deb-src entry for nanopb" >&2
    exit 1
  fi
  log "fetching the nanopb $version source package ($line, a private list)"

  work="$deps_dir/apt"
  mkdir -p "$work/lists/partial" "$work/archives"
  printf '%s\n' "$line" >"$work/sources.list"
  local apt_opts=(-o "Dir::Etc::SourceList=$work/sources.list" -o "Dir::Etc::SourceParts=/dev/null"
    -o "Dir::State::Lists=$work/lists" -o "Dir::Cache::Archives=$work/archives" -q)
  apt-get "${apt_opts[@]}" update
  (cd "$work" && apt-get "${apt_opts[@]}" source --download-only "nanopb=$version")

  local tarball
  tarball=$(ls "$work"/nanopb_"$upstream".orig.tar.* | head -n 1)
  rm -rf "$dest.tmp"
  mkdir -p "$dest.tmp"
  tar -xf "$tarball" -C "$dest.tmp" --strip-components=1
  # The generator installed from the binary package must match the runtime we compile.
  local h
  for h in pb.h pb_common.h pb_decode.h pb_encode.h; do
    if ! cmp -s "$dest.tmp/$h" "/usr/include/$h"; then
      echo "setup: $h from the nanopb source package differs from /usr/include/$h" >&2
      exit 1
    fi
  done
  rm -rf "$dest"
  mv "$dest.tmp" "$dest"
  log "nanopb $upstream runtime sources unpacked in $dest"
}

# The npm registry's packages (package.json): the tests' independent MCAP and Foxglove readers
# and the dashboard's plots, exactly as package-lock.json pins them. Node.js and npm come from
# Debian when the machine has no Node.js of its own.
install_node_packages() {
  if ! command -v npm >/dev/null; then
    log "installing Debian's nodejs and npm"
    as_root env DEBIAN_FRONTEND=noninteractive apt-get update -q
    as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends nodejs npm
  fi
  local stamp="$repo_root/node_modules/.cyclops-lock"
  if [ -f "$stamp" ] && cmp -s "$stamp" "$repo_root/package-lock.json"; then
    log "npm packages present (package-lock.json unchanged)"
    return
  fi
  log "installing the npm packages of package-lock.json"
  (cd "$repo_root" && npm ci --no-audit --no-fund --loglevel=error)
  cp "$repo_root/package-lock.json" "$stamp"
}

install_packages
fetch_nanopb_sources
install_node_packages
