#!/usr/bin/env bash
# Installs the Debian 12 packages HybridArm needs to build, run and test, skipping what is there.
# Uses sudo when not run as root. Safe to run again.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  qt6-base-dev libqt6svg6 qt6-svg-dev libqcustomplot-dev
  libeigen3-dev nlohmann-json3-dev libsqlite3-dev zlib1g-dev libzstd-dev libmd-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-numpy python3-zstandard
  # The HDF5 export (core/store/hdf5_export.cpp) and its h5py test.
  libhdf5-dev python3-h5py
  # pdftotext and pdftoppm read the session report back (sessions report, #17).
  poppler-utils
  xvfb xauth
  # The Debian package (installer/packaging.cmake, installer/check-package.sh): the icon rendered
  # from its SVG, man pages from --help, and the validators the package is checked with.
  librsvg2-bin help2man dpkg-dev desktop-file-utils appstream lintian
  # The real Linux CAN stack under qemu (device_can_vcan_test, scripts/qemu-vcan/): the guest
  # kernel itself is fetched by the test with apt-get download, never installed.
  qemu-system-x86 busybox-static cpio kmod can-utils
  # libFuzzer targets (scripts/fuzz.sh): clang and its runtime libraries (libFuzzer, sanitizers).
  clang libclang-rt-14-dev
  # The house style, checked by the test command (scripts/check-style.sh).
  clang-format clang-tidy
)

# device_can_vcan_test downloads the kernel package linux-image-amd64 depends on: the package
# lists must know it, which a fresh image's empty lists do not.
kernel_lists_ok() { apt-cache depends linux-image-amd64 2>/dev/null | grep -q 'Depends: linux-image-'; }

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)) && kernel_lists_ok; then
  echo "setup: all ${#packages[@]} Debian packages are installed"
  exit 0
fi

if [[ $(id -u) -eq 0 ]]; then
  sudo=()
elif command -v sudo >/dev/null; then
  sudo=(sudo)
else
  echo "setup: these packages are missing and neither root nor sudo is available: ${missing[*]}" >&2
  exit 1
fi

if [[ -r /etc/os-release ]] && ! grep -q '^VERSION_ID="12"' /etc/os-release; then
  echo "setup: warning: this is not Debian 12; package names may differ" >&2
fi

export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -qq
if ((${#missing[@]} > 0)); then
  echo "setup: installing ${missing[*]}"
  "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
if ! kernel_lists_ok; then
  echo "setup: apt knows no linux-image-amd64: device_can_vcan_test cannot fetch its kernel" >&2
  exit 1
fi
