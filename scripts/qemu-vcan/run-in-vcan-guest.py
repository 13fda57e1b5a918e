#!/usr/bin/env python3
"""Runs programs against the real Linux CAN stack: boots Debian's own kernel under qemu with the
can, can_raw, can_dev and vcan modules, brings up vcan0 (and vcan1, left down), and runs each guest
program in turn with can-utils' candump capturing vcan0 as an independent peer.

    run-in-vcan-guest.py --work DIR [--cache DIR] [--timeout S]
                         [--host-check NAME=COMMAND ...] PROGRAM [PROGRAM ...]

For each PROGRAM (basename NAME) the guest makes /out/NAME, exports HYBRIDARM_GUEST_OUT=/out/NAME,
starts `candump -L vcan0,0:0,#1FFFFFFF > /out/NAME/candump.log` (every data, remote and
error frame), runs the program, stops candump, and prints
every file of /out/NAME between marker lines, then NAME's exit code on a line of its own. The
host writes those files to DIR/out/NAME/ and then runs NAME's host check, if given: COMMAND with
{dir} replaced by DIR/out/NAME (split like a shell would, no shell involved).

The kernel comes from the package `linux-image-amd64` depends on, fetched with `apt-get download`
and unpacked with `dpkg -x` into the cache (default $HYBRIDARM_QEMU_CACHE, else
~/.cache/hybridarm-qemu) -- never installed. Needs qemu-system-x86, busybox-static, cpio,
can-utils (installer/setup.sh). Exits 0 only when the guest ran every program, each exited 0 and
each host check passed; any missing tool, download failure, boot failure or timeout is a failure
with a message saying which.

The guest runs on KVM only when a probe boot (a few seconds at most) proves that KVM works here,
otherwise under software emulation (qemu_accel.py); the log says which and why.
Environment: HYBRIDARM_QEMU_ACCEL=auto|kvm|tcg forces the accelerator; HYBRIDARM_KVM_PROBE_DEADLINE_S
(default 5) bounds the probe; HYBRIDARM_QEMU and HYBRIDARM_KVM_DEVICE name another qemu binary and
KVM device node (for the accelerator's tests).
"""

import argparse
import gzip
import lzma
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, str(Path(__file__).resolve().parent))
import qemu_accel  # noqa: E402  (beside this script; its name has no hyphen so it imports)

MODULES = [  # load order: each needs the ones before it (modinfo -F depends)
    "kernel/net/can/can.ko",
    "kernel/net/can/can-raw.ko",
    "kernel/drivers/net/can/dev/can-dev.ko",
    "kernel/drivers/net/can/vcan.ko",
]
# HYBRIDARM_QEMU names another qemu binary (the accelerator tests use a fake one).
QEMU = os.environ.get("HYBRIDARM_QEMU", "qemu-system-x86_64")
# HYBRIDARM_KVM_DEVICE names another KVM device node (the tests stand a plain file in for it).
KVM_DEVICE = os.environ.get("HYBRIDARM_KVM_DEVICE", "/dev/kvm")
TOOLS = {
    QEMU: "qemu-system-x86",
    "cpio": "cpio",
    "candump": "can-utils",
    "apt-get": "apt",
    "dpkg": "dpkg",
    "ldd": "libc-bin",
}
BUSYBOX = "/bin/busybox"  # busybox-static's binary
MARK = "HYBRIDARM-GUEST"


class Failure(Exception):
    pass


def log(msg):
    print(f"vcan-guest: {msg}", flush=True)


def run(cmd, **kw):
    try:
        return subprocess.run(cmd, check=True, capture_output=True, text=True, **kw)
    except FileNotFoundError as e:
        raise Failure(f"cannot run {cmd[0]}: {e}") from e
    except subprocess.CalledProcessError as e:
        raise Failure(f"`{' '.join(cmd)}` failed ({e.returncode}): {e.stderr.strip()}") from e


def check_tools():
    missing = [f"{tool} (package {pkg})" for tool, pkg in TOOLS.items() if not shutil.which(tool)]
    if not os.path.exists(BUSYBOX) or (shutil.which("ldd") and shared_libraries(Path(BUSYBOX))):
        missing.append(f"a static {BUSYBOX} (package busybox-static)")
    if missing:
        raise Failure("missing: " + ", ".join(missing) + "; run installer/setup.sh")


def kernel_package():
    out = run(["apt-cache", "depends", "linux-image-amd64"]).stdout
    m = re.search(r"Depends:\s*(linux-image-[0-9][^\s]*)", out)
    if not m:
        raise Failure("`apt-cache depends linux-image-amd64` names no kernel image package "
                      "(run apt-get update)")
    return m.group(1)


def cached_kernel(cache: Path, pkg: str):
    kdir = cache / pkg
    vmlinuz = kdir / "vmlinuz"
    mods = [kdir / Path(m).name for m in MODULES]
    return (vmlinuz, mods) if vmlinuz.exists() and all(m.exists() for m in mods) else None


def fetch_kernel(cache: Path):
    """vmlinuz and the four modules of Debian's current kernel, cached by package name. When the
    current one cannot be fetched (offline, stale lists) an older cached kernel is used, said so."""
    try:
        return download_kernel(cache)
    except Failure as e:
        older = sorted(cache.glob("linux-image-*")) if cache.is_dir() else []
        for kdir in reversed(older):
            found = cached_kernel(cache, kdir.name)
            if found:
                log(f"NOTE: {e}; using the cached {kdir.name}")
                return found
        raise


def download_kernel(cache: Path):
    pkg = kernel_package()
    if cached := cached_kernel(cache, pkg):
        return cached
    kdir = cache / pkg
    vmlinuz = kdir / "vmlinuz"
    mods = [kdir / Path(m).name for m in MODULES]
    log(f"fetching {pkg} into {cache} (once)")
    kdir.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=cache) as tmp:
        run(["apt-get", "download", pkg], cwd=tmp)
        debs = list(Path(tmp).glob("*.deb"))
        if not debs:
            raise Failure(f"apt-get download {pkg} produced no .deb")
        root = Path(tmp) / "root"
        run(["dpkg", "-x", str(debs[0]), str(root)])
        images = list((root / "boot").glob("vmlinuz-*"))
        moddirs = list((root / "lib/modules").glob("*"))
        if not images or not moddirs:
            raise Failure(f"{debs[0].name} holds no /boot/vmlinuz-* or /lib/modules/*")
        for m, dest in zip(MODULES, mods):
            src = moddirs[0] / m
            if not src.exists():
                xz = src.with_name(src.name + ".xz")
                if not xz.exists():
                    raise Failure(f"{debs[0].name} has no {m}: this kernel lacks CAN modules")
                dest.write_bytes(lzma.decompress(xz.read_bytes()))
            else:
                shutil.copyfile(src, dest)
        shutil.copyfile(images[0], vmlinuz)
    return vmlinuz, mods


def shared_libraries(binary: Path):
    """The files `ldd` lists for a dynamic binary (the loader included); [] for a static one."""
    res = subprocess.run(["ldd", str(binary)], capture_output=True, text=True)
    if res.returncode != 0:
        if "not a dynamic executable" in (res.stdout + res.stderr):
            return []
        raise Failure(f"ldd {binary}: {res.stderr.strip()}")
    libs = []
    for line in res.stdout.splitlines():
        if "not found" in line:
            raise Failure(f"{binary}: shared library {line.strip()}")
        m = re.search(r"(/\S+)\s+\(0x", line)
        if m:
            libs.append(Path(m.group(1)))
    return libs


def init_script(names):
    lines = [
        "#!/bin/busybox sh",
        "/bin/busybox --install -s /bin",
        "mkdir -p /proc /sys /dev /tmp /out",
        "mount -t proc proc /proc",
        "mount -t sysfs sys /sys",
        "mount -t devtmpfs dev /dev",
        "mount -t tmpfs tmp /tmp",
        "mkdir -p /dev/shm && mount -t tmpfs shm /dev/shm",
        "echo 1 > /proc/sys/kernel/printk",
        "export PATH=/bin:/guest",
        "fail() { echo \"" + MARK + " SETUP-FAILED $*\"; poweroff -f; }",
    ]
    for m in MODULES:
        lines.append(f"insmod /modules/{Path(m).name} || fail insmod {Path(m).name}")
    lines += [
        "ip link add dev vcan0 type vcan || fail ip link add vcan0",
        "ip link set up vcan0 || fail ip link set up vcan0",
        "ip link add dev vcan1 type vcan || fail ip link add vcan1",
        f"echo '{MARK} READY'",
        # candump has bound its socket once the kernel lists a raw socket's receiver (ident "raw";
        # idle devices show "no entry"); the previous candump's went away when it exited.
        "wait_candump() { n=0; while ! grep -q ' raw$' /proc/net/can/rcvlist_all 2>/dev/null; do "
        "n=$((n+1)); [ $n -gt 200 ] && return 1; sleep 0.05; done; }",
    ]
    for name in names:
        lines += [
            f"d=/out/{name}; mkdir -p $d",
            # -e cannot go with -L: the error mask comes in the filter list (#mask), with 0:0 to
            # keep every data and remote frame.
            "candump -L vcan0,0:0,#1FFFFFFF > $d/candump.log 2> $d/candump.err & cd_pid=$!",
            f"wait_candump || echo '{MARK} NOTE {name}: candump did not bind in time'",
            f"HYBRIDARM_GUEST_OUT=$d /guest/{name} > $d/stdout.txt 2>&1; rc=$?",
            # candump reads its socket within microseconds; a second is ample before SIGTERM, on
            # which it leaves its loop and flushes the log.
            "sleep 1; kill -TERM $cd_pid; wait $cd_pid",
            "for f in $d/*; do",
            f"  echo \"{MARK} FILE-BEGIN {name}/$(basename $f)\"",
            "  cat $f",
            f"  echo \"{MARK} FILE-END\"",
            "done",
            f"echo \"{MARK} EXIT {name} $rc\"",
        ]
    lines += [f"echo '{MARK} DONE'", "poweroff -f", ""]
    return "\n".join(lines)


def build_initramfs(work: Path, programs, mods):
    root = work / "initramfs"
    if root.exists():
        shutil.rmtree(root)
    for d in ("bin", "guest", "modules", "etc"):
        (root / d).mkdir(parents=True)
    shutil.copy2(BUSYBOX, root / "bin/busybox")
    for m in mods:
        shutil.copyfile(m, root / "modules" / m.name)
    binaries = [(p, root / "guest" / p.name) for p in programs]
    binaries.append((Path(shutil.which("candump")), root / "bin/candump"))
    for src, dest in binaries:
        shutil.copy2(src, dest)
        for lib in shared_libraries(src):
            target = root / lib.relative_to("/")
            if not target.exists():
                target.parent.mkdir(parents=True, exist_ok=True)
                shutil.copy2(lib.resolve(), target)
    init = root / "init"
    init.write_text(init_script([p.name for p in programs]))
    init.chmod(0o755)
    return cpio_gzip(root, work / "initrd.gz")


def cpio_gzip(root: Path, dest: Path):
    files = sorted(str(p.relative_to(root)) for p in root.rglob("*"))
    cpio = subprocess.run(["cpio", "-o", "-H", "newc", "--quiet"], cwd=root,
                          input="\n".join(files).encode(), capture_output=True)
    if cpio.returncode != 0:
        raise Failure(f"cpio failed: {cpio.stderr.decode().strip()}")
    dest.write_bytes(gzip.compress(cpio.stdout, compresslevel=1))
    return dest


def build_probe_initramfs(work: Path):
    """The KVM probe's guest: busybox and an /init that prints the probe's marker and powers off."""
    root = work / "probe-initramfs"
    if root.exists():
        shutil.rmtree(root)
    (root / "bin").mkdir(parents=True)
    shutil.copy2(BUSYBOX, root / "bin/busybox")
    init = root / "init"
    init.write_text(f"#!/bin/busybox sh\n/bin/busybox echo {qemu_accel.PROBE_MARK}\n"
                    "/bin/busybox poweroff -f\n")
    init.chmod(0o755)
    return cpio_gzip(root, work / "probe-initrd.gz")


def qemu_command(vmlinuz: Path, initrd: Path, memory_mb: int):
    return [QEMU, "-m", str(memory_mb), "-nographic", "-no-reboot", "-kernel", str(vmlinuz),
            "-initrd", str(initrd), "-append", "console=ttyS0 quiet loglevel=1 panic=-1"]


def choose_accelerator(work: Path, vmlinuz: Path):
    deadline = float(os.environ.get("HYBRIDARM_KVM_PROBE_DEADLINE_S",
                                    qemu_accel.DEFAULT_PROBE_DEADLINE_S))
    try:
        choice = qemu_accel.choose_accelerator(
            lambda: qemu_command(vmlinuz, build_probe_initramfs(work), 128),
            kvm_device=KVM_DEVICE, deadline_s=deadline)
    except ValueError as e:
        raise Failure(str(e)) from e
    log(f"accelerator: {choice.accel}, because {choice.reason}")
    return choice


def boot(work: Path, vmlinuz: Path, initrd: Path, timeout: float):
    cmd = qemu_command(vmlinuz, initrd, 512)
    cmd[1:1] = choose_accelerator(work, vmlinuz).qemu_args()
    log("booting: " + " ".join(cmd))
    t0 = time.monotonic()
    try:
        res = subprocess.run(cmd, stdin=subprocess.DEVNULL, capture_output=True, timeout=timeout)
    except subprocess.TimeoutExpired as e:
        (work / "console.txt").write_bytes(e.stdout or b"")
        raise Failure(f"the guest did not finish within {timeout:.0f} s; console in "
                      f"{work / 'console.txt'}") from e
    console = res.stdout.decode(errors="replace").replace("\r", "")
    (work / "console.txt").write_text(console)
    log(f"guest ran for {time.monotonic() - t0:.1f} s (console in {work / 'console.txt'})")
    if res.returncode != 0:
        raise Failure(f"qemu exited with {res.returncode}: {res.stderr.decode().strip()}")
    return console


def parse_console(console: str, names, out: Path):
    """Writes the guest's files under out/NAME/ and returns {name: exit code}."""
    if f"{MARK} SETUP-FAILED" in console:
        raise Failure("guest set-up failed: " +
                      console.split(f"{MARK} SETUP-FAILED", 1)[1].splitlines()[0].strip())
    if f"{MARK} READY" not in console:
        raise Failure("the guest never reached its init script (kernel or initramfs problem); "
                      "see the console")
    codes, current, buf = {}, None, []
    for line in console.split("\n"):
        if current is not None:
            if line == f"{MARK} FILE-END":
                dest = out / current
                dest.parent.mkdir(parents=True, exist_ok=True)
                dest.write_text("".join(x + "\n" for x in buf))
                current, buf = None, []
            else:
                buf.append(line)
            continue
        if line.startswith(f"{MARK} FILE-BEGIN "):
            current = line.split(" ", 2)[2]
        elif line.startswith(f"{MARK} EXIT "):
            _, _, name, rc = line.split(" ")
            codes[name] = int(rc)
        elif line.startswith(f"{MARK} NOTE "):
            log(line[len(MARK) + 1:])
    missing = [n for n in names if n not in codes]
    if missing:
        raise Failure("the guest stopped before reporting " + ", ".join(missing) +
                      "; see the console")
    return codes


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--work", required=True, type=Path, help="scratch and output folder")
    ap.add_argument("--cache", type=Path, default=Path(os.environ.get(
        "HYBRIDARM_QEMU_CACHE", Path.home() / ".cache/hybridarm-qemu")))
    ap.add_argument("--timeout", type=float, default=180.0, help="seconds for the whole guest run")
    ap.add_argument("--host-check", action="append", default=[], metavar="NAME=COMMAND")
    ap.add_argument("programs", nargs="+", type=Path)
    args = ap.parse_args()
    t0 = time.monotonic()
    try:
        checks = {}
        for spec in args.host_check:
            name, sep, command = spec.partition("=")
            if not sep or not command:
                raise Failure(f"--host-check '{spec}' is not NAME=COMMAND")
            checks[name] = command
        programs = [p.resolve() for p in args.programs]
        for p in programs:
            if not os.access(p, os.X_OK):
                raise Failure(f"guest program {p} does not exist or is not executable")
        names = [p.name for p in programs]
        for name in checks:
            if name not in names:
                raise Failure(f"--host-check for {name}, which is not a guest program")
        check_tools()
        args.work.mkdir(parents=True, exist_ok=True)
        out = args.work / "out"
        if out.exists():
            shutil.rmtree(out)
        vmlinuz, mods = fetch_kernel(args.cache)
        initrd = build_initramfs(args.work, programs, mods)
        console = boot(args.work, vmlinuz, initrd, args.timeout)
        codes = parse_console(console, names, out)
        failed = []
        for name in names:
            stdout = out / name / "stdout.txt"
            print(f"---- {name} (exit {codes[name]})")
            if stdout.exists():
                print(stdout.read_text(), end="")
            if codes[name] != 0:
                failed.append(f"{name} exited with {codes[name]}")
        for name, command in checks.items():
            cmd = [c.replace("{dir}", str(out / name)) for c in shlex.split(command)]
            print(f"---- host check of {name}: {' '.join(cmd)}", flush=True)
            rc = subprocess.run(cmd).returncode
            if rc != 0:
                failed.append(f"the host check of {name} failed ({rc})")
        log(f"captures in {out}; total {time.monotonic() - t0:.1f} s")
        if failed:
            raise Failure("; ".join(failed))
    except Failure as e:
        print(f"vcan-guest: FAILED: {e}", file=sys.stderr, flush=True)
        return 1
    log("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
