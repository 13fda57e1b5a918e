#!/usr/bin/env python3
"""Copies the screenshots that the offscreen tests take into docs/images, or, with --check,
fails when docs/images is not what a copy would make.

docs/images/manifest.txt lists each image with the CTest test that takes it and that test's
source; the test writes a file of the same name into <build>/test-artifacts.

What --check compares, and why not pixels: a screenshot of a live session differs from run to
run (the plots show what the simulation did in the seconds the test ran, on a loaded machine the
status bar's figures too), so a pixel comparison would fail on every run, or need a tolerance
that lets real changes through. What is deterministic is checked: docs/images holds exactly the
images of the manifest and the documentation shows each of them; each is named in its test's
source, and the test wrote it in this build (newer than the test's executable); the committed
image and the fresh one are both complete PNGs (chunk CRCs, image data that inflates to its
size) with the same width, height, bit depth and colour type. A changed window layout changes
the size of a dialog's screenshot; a changed window size every one.

Usage: scripts/update-doc-images.py [--build build/dev] [--check]
"""
import argparse
import pathlib
import re
import shutil
import struct
import sys
import zlib

SOURCE = pathlib.Path(__file__).resolve().parent.parent
IMAGES = SOURCE / "docs" / "images"
MANIFEST = IMAGES / "manifest.txt"
CHANNELS = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}  # PNG colour type -> samples per pixel


class Problem(Exception):
    pass


def png_header(path):
    """(width, height, bit depth, colour type) of a complete, undamaged PNG; Problem if not."""
    data = path.read_bytes()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise Problem(f"{path} is not a PNG")
    at, header, idat, end = 8, None, b"", False
    while at + 12 <= len(data):
        (length,) = struct.unpack(">I", data[at:at + 4])
        kind, body = data[at + 4:at + 8], data[at + 8:at + 8 + length]
        (crc,) = struct.unpack(">I", data[at + 8 + length:at + 12 + length])
        if zlib.crc32(kind + body) != crc:
            raise Problem(f"{path}: chunk {kind!r} is damaged (CRC)")
        if kind == b"IHDR":
            header = struct.unpack(">IIBB", body[:10])
        elif kind == b"IDAT":
            idat += body
        elif kind == b"IEND":
            end = True
            break
        at += 12 + length
    if header is None or not end:
        raise Problem(f"{path} is truncated (no IHDR or IEND)")
    width, height, depth, colour = header
    row = (width * CHANNELS.get(colour, 1) * depth + 7) // 8
    if len(zlib.decompress(idat)) != height * (1 + row):
        raise Problem(f"{path}: the image data does not fill {width} x {height}")
    return header


def read_manifest():
    entries = {}
    for number, line in enumerate(MANIFEST.read_text().splitlines(), 1):
        if not line.strip() or line.startswith("#"):
            continue
        fields = line.split()
        if len(fields) != 3 or not fields[0].endswith(".png"):
            raise Problem(f"{MANIFEST}:{number}: want 'IMAGE.png TEST SOURCE', got '{line}'")
        if fields[0] in entries:
            raise Problem(f"{MANIFEST}:{number}: {fields[0]} is listed twice")
        entries[fields[0]] = (fields[1], SOURCE / fields[2])
    return entries


def shown_images():
    """{image: [pages]} for every images/NAME the documentation shows."""
    shown = {}
    for page in sorted((SOURCE / "docs").glob("*.md")):
        for name in re.findall(r"\]\(images/([^)\s]+)\)", page.read_text()):
            shown.setdefault(name, []).append(page.name)
    return shown


def fresh_artifact(build, image, test, source):
    """The test's artifact for image, checked to come from this build's run of the test."""
    if f'"{image}"' not in source.read_text():
        raise Problem(f"{source.relative_to(SOURCE)} does not write {image} (manifest: {test})")
    artifact = build / "test-artifacts" / image
    executables = list((build / "tests").rglob(test))
    if not executables:
        raise Problem(f"{build} has no test executable {test} (build it first)")
    if not artifact.is_file():
        raise Problem(f"{artifact} is missing: run ctest --test-dir {build} -R '^{test}$'")
    if artifact.stat().st_mtime < max(e.stat().st_mtime for e in executables):
        raise Problem(f"{artifact} is older than {test}: run ctest --test-dir {build} -R '^{test}$'")
    return artifact


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--build", type=pathlib.Path, default=SOURCE / "build" / "dev")
    parser.add_argument("--check", action="store_true")
    args = parser.parse_args()
    problems = []
    try:
        entries = read_manifest()
    except Problem as e:
        print(f"doc images: {e}", file=sys.stderr)
        return 1
    shown = shown_images()
    for name in sorted(set(shown) - set(entries)):
        problems.append(f"{', '.join(shown[name])} show images/{name}, which the manifest lacks")
    for name in sorted(set(entries) - set(shown)):
        problems.append(f"images/{name} is in the manifest but no page in docs/ shows it")
    present = {p.name for p in IMAGES.iterdir()} - {MANIFEST.name}
    if args.check:
        for name in sorted(present - set(entries)):
            problems.append(f"docs/images/{name} is not in the manifest")
    for image, (test, source) in sorted(entries.items()):
        try:
            artifact = fresh_artifact(args.build, image, test, source)
            fresh = png_header(artifact)
            if args.check:
                committed = IMAGES / image
                if not committed.is_file():
                    raise Problem(f"docs/images/{image} is missing: run {sys.argv[0]}")
                if png_header(committed) != fresh:
                    raise Problem(f"docs/images/{image} is {png_header(committed)} (width, height, "
                                  f"depth, colour type), {test} now takes {fresh}: run "
                                  f"scripts/update-doc-images.py and look at the new image")
            else:
                shutil.copyfile(artifact, IMAGES / image)
                print(f"docs/images/{image} <- {artifact} ({fresh[0]} x {fresh[1]})")
        except Problem as e:
            problems.append(str(e))
    if not args.check:
        for name in sorted(present - set(entries)):
            (IMAGES / name).unlink()
            print(f"docs/images/{name} removed (not in the manifest)")
    for text in problems:
        print(f"doc images: {text}", file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
