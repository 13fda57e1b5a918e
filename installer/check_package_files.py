#!/usr/bin/env python3
"""Checks the installed files of the hybridarm package (a root made with dpkg -x) against what
they claim: the desktop entry, the AppStream metainfo and the programs name each other; every
hicolor PNG has the size of its directory; each program has a man page, hybridarm-cli's with
every command its --help lists; the examples agree with the default profile and the control
loop; the installed documentation's images are there. The validators (desktop-file-validate,
appstreamcli) check the formats; this checks what they cannot know. Used by check-package.sh.
"""
import argparse
import configparser
import gzip
import json
import pathlib
import re
import struct
import subprocess
import sys
import xml.etree.ElementTree as ET

SOURCE = pathlib.Path(__file__).resolve().parent.parent
problems = []


def problem(text):
    problems.append(text)


def png_size(path):
    """(width, height) from a PNG's IHDR, or None when it is not a PNG."""
    data = path.read_bytes()[:24]
    if len(data) < 24 or data[:8] != b"\x89PNG\r\n\x1a\n" or data[12:16] != b"IHDR":
        return None
    return struct.unpack(">II", data[16:24])


def check_desktop_and_metainfo(root, version):
    share = root / "usr/share"
    desktops = sorted((share / "applications").glob("*.desktop"))
    metainfos = sorted((share / "metainfo").glob("*.metainfo.xml"))
    if len(desktops) != 1 or len(metainfos) != 1:
        problem(f"one .desktop and one metainfo expected, found {desktops} and {metainfos}")
        return None
    desktop, metainfo = desktops[0], metainfos[0]
    entry = configparser.ConfigParser(interpolation=None)
    entry.optionxform = str
    entry.read(desktop, encoding="utf-8")
    d = entry["Desktop Entry"]
    program = d["Exec"].split()[0]
    if not (root / "usr/bin" / program).is_file():
        problem(f"{desktop.name}: Exec={d['Exec']} is not a program of the package")
    component = ET.parse(metainfo).getroot()
    cid = component.findtext("id")
    if metainfo.name != f"{cid}.metainfo.xml" or desktop.name != f"{cid}.desktop":
        problem(f"the component ID {cid} does not name {metainfo.name} and {desktop.name}")
    launchable = component.findtext("launchable[@type='desktop-id']")
    if launchable != desktop.name:
        problem(f"{metainfo.name}: launchable {launchable}, the desktop entry is {desktop.name}")
    releases = [r.get("version") for r in component.iter("release")]
    if not releases or releases[0] != version:
        problem(f"{metainfo.name}: latest release {releases[:1]}, the package is {version}")
    for binary in component.iter("binary"):
        if not (root / "usr/bin" / binary.text).is_file():
            problem(f"{metainfo.name}: provides {binary.text}, which the package lacks")
    return d["Icon"]


def check_icons(root, icon):
    hicolor = root / "usr/share/icons/hicolor"
    if not (hicolor / "scalable/apps" / f"{icon}.svg").is_file():
        problem(f"no scalable/apps/{icon}.svg in the hicolor theme")
    pngs = sorted(hicolor.glob(f"*/apps/{icon}.png"))
    sizes = []
    for png in pngs:
        folder = png.parent.parent.name
        size = png_size(png)
        if size is None or folder != f"{size[0]}x{size[1]}":
            problem(f"{png.relative_to(root)} is {size}, its folder says {folder}")
        sizes.append(size[0] if size else 0)
    for wanted in (16, 32, 48, 64, 128, 256):
        if wanted not in sizes:
            problem(f"the icon {icon} has no {wanted}x{wanted} PNG (has {sorted(sizes)})")


def cli_commands(cli):
    """The commands hybridarm-cli --help lists."""
    text = subprocess.run([cli, "--help"], capture_output=True, text=True, check=True).stdout
    block = text.split("Commands:", 1)[1].split("\n\n", 1)[0]
    return [m.group(1) for m in re.finditer(r"^  ([a-z][a-z-]*) ", block, re.M)]


def check_man_pages(root, version):
    for program in sorted((root / "usr/bin").iterdir()):
        page = root / "usr/share/man/man1" / f"{program.name}.1.gz"
        if not page.is_file():
            problem(f"{program.name} has no man page")
            continue
        text = gzip.decompress(page.read_bytes()).decode()
        if not re.search(rf'^\.TH {re.escape(program.name).upper()} "?1"? .*{re.escape(version)}',
                         text, re.M):
            problem(f"{page.name}: no .TH line for {program.name} {version}")
        if program.name == "hybridarm-cli":
            for command in cli_commands(program):
                if f'.SS "hybridarm-cli {command}' not in text:
                    problem(f"{page.name} lacks the command '{command}' that --help lists")


def check_examples(root):
    examples = root / "usr/share/doc/hybridarm/examples"
    profile = json.loads((root / "usr/share/hybridarm/profiles/paper-j2.json").read_text())
    network = configparser.ConfigParser(interpolation=None, comment_prefixes=("#",))
    network.optionxform = str
    network.read(examples / "can0.network")
    if network["Match"]["Name"] != profile["can"]["interface"]:
        problem(f"can0.network matches {network['Match']['Name']}, "
                f"the profile's can.interface is {profile['can']['interface']}")
    if int(network["CAN"]["BitRate"]) != profile["can"]["bitrate_bit_s"]:
        problem(f"can0.network: BitRate={network['CAN']['BitRate']}, "
                f"the profile's can.bitrate_bit_s is {profile['can']['bitrate_bit_s']}")
    if not network["CAN"].get("RestartSec"):
        problem("can0.network sets no RestartSec (restart-ms after a bus-off)")
    # The loop asks for this SCHED_FIFO priority; the limit must allow it.
    header = (SOURCE / "core/rt/control_loop.h").read_text()
    asked = int(re.search(r"int rt_priority = (\d+);", header).group(1))
    limits = {}
    for line in (examples / "hybridarm-realtime.conf").read_text().splitlines():
        fields = line.split()
        if fields and not fields[0].startswith("#"):
            if len(fields) != 4 or fields[1] != "-":
                problem(f"hybridarm-realtime.conf: '{line}' is not 'DOMAIN - ITEM VALUE'")
                continue
            limits[(fields[0], fields[2])] = fields[3]
    if int(limits.get(("@hybridarm", "rtprio"), 0)) < asked:
        problem(f"hybridarm-realtime.conf grants @hybridarm rtprio "
                f"{limits.get(('@hybridarm', 'rtprio'))}, the loop asks for {asked}")
    if limits.get(("@hybridarm", "memlock")) != "unlimited":
        problem("hybridarm-realtime.conf does not grant @hybridarm memlock unlimited")
    rules = (examples / "70-hybridarm-can-adapter.rules").read_text()
    if not re.search(r'^SUBSYSTEM=="net", ACTION=="add", ATTR\{type\}=="280"', rules, re.M):
        problem("70-hybridarm-can-adapter.rules has no rule for CAN (type 280) interfaces")


def check_docs(root):
    doc = root / "usr/share/doc/hybridarm"
    for page in sorted(doc.glob("*.md")):
        for target in re.findall(r"\]\(([^)#]+)\)", page.read_text()):
            if "://" in target:
                continue
            if target.startswith("images/") and not (doc / target).is_file():
                problem(f"{page.name} shows {target}, which the package lacks")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--root", type=pathlib.Path, required=True)
    parser.add_argument("--version", required=True)
    args = parser.parse_args()
    icon = check_desktop_and_metainfo(args.root, args.version)
    if icon:
        check_icons(args.root, icon)
    check_man_pages(args.root, args.version)
    check_examples(args.root)
    check_docs(args.root)
    for text in problems:
        print(f"check-package: {text}", file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
