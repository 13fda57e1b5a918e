#!/usr/bin/env python3
"""Checks that the package's Depends pull in every shared library its programs need, the ones
dlopen()ed at run time included (Qt's platform plugins, which dpkg-shlibdeps cannot see), so
that `apt-get install ./hybridarm_*.deb` on a clean Debian 12 brings all of them.

The programs run from the scratch root under the dynamic loader's trace (LD_DEBUG=files): the CLI
(version, the paper's figures on the offscreen platform), the GUI's help and the GUI itself on an
X server (xvfb-run: the xcb plugin and the X libraries) and on the offscreen platform. The trace
says who loaded what: what the executables link, recursively, and the platform plugin with what
it links, are needed, and each needed object's Debian package (dpkg -S) must be in the closure
of the Depends line (apt-cache depends --recurse, hard dependencies only) or be Essential. What
else was dlopen()ed (plugins Qt loads because they are installed here) is listed, not judged.
Used by check-package.sh.
"""
import argparse
import os
import pathlib
import re
import subprocess
import sys
import tempfile


def run_traced(command, trace_dir, name):
    """Runs command with the loader's trace into trace_dir/name.PID; name None: the command
    sets the trace itself (for xvfb-run, whose shell and X server are no business of ours)."""
    env = dict(os.environ)
    if name is not None:
        env.update(LD_DEBUG="files", LD_DEBUG_OUTPUT=str(trace_dir / name))
    result = subprocess.run(command, env=env, capture_output=True, text=True, timeout=300)
    if result.returncode != 0:
        sys.exit(f"check-package: {' '.join(map(str, command))} failed "
                 f"(exit {result.returncode}): {result.stderr.strip()}")


def required_objects(trace_dir, root):
    """The shared objects the programs need, and the others they loaded.

    Needed: what the executables link (DT_NEEDED, recursively) and the Qt platform plugin with
    what it links; a program cannot start without them. The others were dlopen()ed because they
    are on this machine (Qt loads every image format plugin it finds, and libXcursor for cursor
    themes), with what they link: a clean machine without them runs without them.
    """
    loaded, edges, opened = set(), {}, set()
    for trace in trace_dir.iterdir():
        for line in trace.read_text(errors="replace").splitlines():
            if m := re.search(r"calling init: (/\S+)", line):
                loaded.add(m.group(1))
            elif m := re.search(r"file=(\S+) \[\d+\];\s+needed by (\S+) \[", line):
                edges.setdefault(m.group(2), set()).add(m.group(1))
            elif m := re.search(r"file=(\S+) \[\d+\];\s+dynamically loaded by", line):
                opened.add(m.group(1))
    by_name = {}
    for path in loaded:
        by_name.setdefault(os.path.basename(path), set()).add(path)
    resolve = lambda name: {name} & loaded if name.startswith("/") else by_name.get(name, set())
    programs = {parent for parent in edges if parent.startswith(str(root))}
    platforms = {p for name in opened for p in resolve(name) if "/qt6/plugins/platforms/" in p}
    needed, todo = set(), list(programs | platforms)
    while todo:
        path = todo.pop()
        if path in needed:
            continue
        needed.add(path)
        for child in edges.get(path, ()):
            todo.extend(resolve(child))
    needed |= {p for p in loaded if os.path.basename(p).startswith("ld-linux")}  # the loader
    inside = lambda path: path.startswith(str(root))
    return ({p for p in needed if not inside(p)}, {p for p in loaded - needed if not inside(p)},
            platforms)


def owning_packages(paths):
    """{path: package} through one dpkg -S; dpkg may know a path under /usr by its /lib form or
    the other way round (merged /usr)."""
    forms = {}
    for path in paths:
        forms[path] = [path, path[len("/usr"):] if path.startswith("/usr/lib/") else "/usr" + path]
    r = subprocess.run(["dpkg", "-S"] + sorted({f for fs in forms.values() for f in fs}),
                       capture_output=True, text=True)
    known = {}
    for line in r.stdout.splitlines():
        packages, _, path = line.partition(": ")
        known[path] = packages.split(",")[0].split(":")[0].strip()
    return {path: next((known[f] for f in fs if f in known), None) for path, fs in forms.items()}


def depends_closure(depends_line):
    """Every package the Depends line pulls in, recursively, through hard dependencies."""
    names = sorted({re.split(r"[\s(:]", alt.strip())[0]
                    for clause in depends_line.split(",") for alt in clause.split("|")})
    r = subprocess.run(["apt-cache", "depends", "--recurse", "--no-recommends", "--no-suggests",
                        "--no-conflicts", "--no-breaks", "--no-replaces", "--no-enhances"] + names,
                       capture_output=True, text=True, check=True)
    closure = {line.strip().split(":")[0] for line in r.stdout.splitlines()
               if line and not line.startswith(" ") and not line.startswith("<")}
    essential = subprocess.run(["dpkg-query", "-W", "-f", "${Package} ${Essential}\\n"],
                               capture_output=True, text=True, check=True).stdout
    closure |= {line.split()[0] for line in essential.splitlines() if line.endswith(" yes")}
    return closure


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--root", type=pathlib.Path, required=True)
    parser.add_argument("--deb", required=True)
    parser.add_argument("--work", type=pathlib.Path, required=True)
    args = parser.parse_args()
    bin_dir = args.root / "usr/bin"
    cli, gui = bin_dir / "hybridarm-cli", bin_dir / "hybridarm"
    trace = args.work / "trace"
    trace.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=args.work) as tmp:
        db = pathlib.Path(tmp) / "sessions.sqlite"
        run_traced([cli, "--version"], trace, "cli-version")
        run_traced([cli, "reproduce", "--out", pathlib.Path(tmp) / "figures"], trace, "cli-reproduce")
        run_traced(["env", "-u", "DISPLAY", "-u", "WAYLAND_DISPLAY", "-u", "QT_QPA_PLATFORM", gui,
                    "--help"], trace, "gui-help")
        run_traced(["env", "-u", "QT_QPA_PLATFORM", "xvfb-run", "-a", "-s", "-screen 0 1600x1000x24",
                    "env", "LD_DEBUG=files", f"LD_DEBUG_OUTPUT={trace / 'gui-xcb'}", gui,
                    "--db", db, "--quit-after", "1000"], trace, None)
        run_traced(["env", "QT_QPA_PLATFORM=offscreen", gui, "--db", db, "--quit-after", "500"],
                   trace, "gui-offscreen")
    needed, optional, platforms = required_objects(trace, args.root)
    if not any(p.endswith("/platforms/libqxcb.so") for p in platforms):
        sys.exit("check-package: the GUI under xvfb-run did not load Qt's xcb plugin; the trace "
                 f"is incomplete ({trace})")
    depends = subprocess.run(["dpkg-deb", "-f", args.deb, "Depends"], capture_output=True,
                             text=True, check=True).stdout.strip()
    closure = depends_closure(depends)
    owners = owning_packages(needed)
    missing = {p: pkg for p, pkg in owners.items() if pkg is None or pkg not in closure}
    for path, pkg in sorted(missing.items()):
        print(f"check-package: {path} (package {pkg or 'none'}) is needed but not pulled in by "
              f"Depends: {depends}", file=sys.stderr)
    if not missing:
        print(f"{len(needed)} shared objects needed, from {len(set(owners.values()))} packages, "
              f"all among the {len(closure)} that Depends pulls in; "
              f"{len(optional)} more loaded because this machine has them:")
        for path in sorted(optional):
            print(f"  {path}")
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main())
