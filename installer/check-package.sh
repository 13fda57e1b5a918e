#!/usr/bin/env bash
# Builds the Debian package from a configured and built tree (cpack; it rebuilds only what is out
# of date), installs it into a scratch root with dpkg -x and checks it from the installed files:
# the programs run (version, the paper's figures, help without a display), the desktop entry and
# the AppStream metainfo validate, icons, man pages and examples are what they claim, every
# library the programs load comes with the package's Depends, and lintian finds nothing.
# Usage: installer/check-package.sh [BUILD_DIR]   (default build/dev; the .deb stays in
# BUILD_DIR/package)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/dev}

fail() {
  echo "check-package: $*" >&2
  exit 1
}
step() { echo "-- $*"; }

[[ -f $build/CPackConfig.cmake ]] ||
  fail "$build is not a configured build tree with the package (run installer/build.sh dev)"
for tool in cpack dpkg-deb desktop-file-validate appstreamcli lintian python3 xvfb-run; do
  command -v "$tool" >/dev/null || fail "$tool is missing (installer/setup.sh installs it)"
done

step "cpack"
log=$(cd "$build" && cpack -G DEB 2>&1) || {
  echo "$log" >&2
  fail "cpack failed"
}
deb=$(sed -n 's/^CPack: - package: \(.*\.deb\) generated\.$/\1/p' <<<"$log")
[[ -n $deb && -f $deb ]] || fail "cpack reported no .deb:"$'\n'"$log"
version=$(dpkg-deb -f "$deb" Version)
echo "$deb: $(du -k "$deb" | cut -f1) kB, version $version"
echo "Depends: $(dpkg-deb -f "$deb" Depends)"

scratch=$(mktemp -d "${TMPDIR:-/tmp}/hybridarm-package-XXXXXX")
trap 'rm -rf "$scratch"' EXIT
root=$scratch/root
dpkg -x "$deb" "$root"
cli=$root/usr/bin/hybridarm-cli
gui=$root/usr/bin/hybridarm
share=$root/usr/share

step "the programs, from the installed files"
headless=(env -u DISPLAY -u WAYLAND_DISPLAY -u QT_QPA_PLATFORM)
[[ $("$cli" --version) == "hybridarm-cli $version" ]] ||
  fail "hybridarm-cli --version says '$("$cli" --version)', the package is $version"
[[ $("${headless[@]}" "$gui" --version) == "hybridarm $version" ]] ||
  fail "hybridarm --version does not say 'hybridarm $version'"
help=$("${headless[@]}" "$gui" --help) || fail "hybridarm --help failed without a display"
grep -q -- '--plant' <<<"$help" || fail "hybridarm --help does not describe --plant:"$'\n'"$help"
"$cli" reproduce --out "$scratch/reproduce" >"$scratch/reproduce.txt" ||
  fail "hybridarm-cli reproduce failed: $(cat "$scratch/reproduce.txt")"
for fig in fig5a fig5b fig6 fig7 fig8 fig9 fig10a fig10b; do
  for ext in csv png; do
    [[ -s $scratch/reproduce/$fig.$ext ]] || fail "hybridarm-cli reproduce wrote no $fig.$ext"
  done
done
# The profile and DBC files are the ones the programs have built in.
"$cli" can load --profile "$share/hybridarm/profiles/paper-j2.json" >"$scratch/can-load.txt" ||
  fail "the installed profile is refused: $(cat "$scratch/can-load.txt")"
cmp -s "$share/hybridarm/profiles/paper-j2.json" resources/profiles/paper-j2.json ||
  fail "the installed profile differs from resources/profiles/paper-j2.json"
cmp -s "$share/hybridarm/can/hybridarm.dbc" resources/can/hybridarm.dbc ||
  fail "the installed DBC differs from resources/can/hybridarm.dbc"

step "desktop entry, AppStream metainfo, icons, man pages, examples"
python3 installer/check_package_files.py --root "$root" --version "$version"
desktop-file-validate "$share"/applications/*.desktop
appstreamcli validate --no-net "$share"/metainfo/*.metainfo.xml

step "Depends: every library the programs load comes with it"
python3 installer/check_package_depends.py --root "$root" --deb "$deb" --work "$scratch/ld"

step "lintian"
# No tag is suppressed: what lintian still reports as information is explained in
# docs/packaging.md ("lintian").
lintian --fail-on error,warning --display-info "$deb" ||
  fail "lintian found errors or warnings in $deb"
echo "check-package: $deb is good"
