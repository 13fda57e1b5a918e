#!/usr/bin/env bash
# Sets everything up on a fresh Debian 12 machine, builds, and starts HybridArm on the simulated
# exoskeleton. Extra arguments go to the application (see: build/dev/app/hybridarm --help).
set -euo pipefail
cd "$(dirname "$0")/.."
installer/setup.sh
installer/build.sh dev hybridarm hybridarm-cli
app=(build/dev/app/hybridarm --plant sim "$@")
if [[ -z "${DISPLAY:-}" && -z "${WAYLAND_DISPLAY:-}" && -z "${QT_QPA_PLATFORM:-}" ]]; then
  echo "run: no display found; starting under a virtual X server (xvfb-run)." >&2
  exec xvfb-run -a -s "-screen 0 1600x1000x24" "${app[@]}"
fi
exec "${app[@]}"
