"""Which accelerator a qemu guest runs on: KVM only where a short probe boot proves it works.

A /dev/kvm that exists and is read-write is no proof: on some virtual machines the CPU has no
vmx/svm flag while a paravirtualised KVM module is loaded, and `qemu -enable-kvm -cpu host` then
hangs for ever at "Booting from ROM" (issue #14). So KVM is used only after a probe guest booted
on it within a deadline and printed a marker; otherwise the guest runs under TCG (software
emulation), which always works.

    choose_accelerator(qemu, probe_cmd, kvm_device, env, deadline_s) -> Choice

HYBRIDARM_QEMU_ACCEL=kvm|tcg|auto (default auto) forces either one; a forced KVM is not probed.
The decision is a plain function of its arguments so that tests can hand it a fake qemu.
"""

import os
import subprocess
import time
from dataclasses import dataclass

ENV_ACCEL = "HYBRIDARM_QEMU_ACCEL"
PROBE_MARK = "HYBRIDARM-KVM-PROBE-OK"
DEFAULT_PROBE_DEADLINE_S = 5.0
KVM_ARGS = ["-enable-kvm", "-cpu", "host"]


@dataclass(frozen=True)
class Choice:
    accel: str   # "kvm" or "tcg"
    reason: str  # one sentence: why

    def qemu_args(self):
        """The arguments that select the accelerator (none for TCG, qemu's default)."""
        return list(KVM_ARGS) if self.accel == "kvm" else []


def probe_kvm(probe_cmd, deadline_s):
    """Runs probe_cmd (a qemu command line with KVM arguments that boots a guest printing
    PROBE_MARK on its console, then powering off) for at most deadline_s seconds.
    Returns (worked, what happened)."""
    t0 = time.monotonic()
    try:
        proc = subprocess.Popen(probe_cmd, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, start_new_session=True)
    except OSError as e:
        return False, f"the probe could not start {probe_cmd[0]}: {e}"
    try:
        out, err = proc.communicate(timeout=deadline_s)
    except subprocess.TimeoutExpired:
        kill_group(proc)
        return False, f"the probe guest did not boot within {deadline_s:g} s (KVM hangs)"
    elapsed = time.monotonic() - t0
    text = out.decode(errors="replace")
    if PROBE_MARK in text:
        return True, f"a probe guest booted on KVM in {elapsed:.1f} s"
    detail = (err.decode(errors="replace").strip().splitlines() or ["no message"])[-1]
    return False, f"the probe guest failed on KVM (exit {proc.returncode}: {detail})"


def kill_group(proc):
    """Kills the process and whatever it started (qemu may fork helpers), then reaps it."""
    try:
        os.killpg(proc.pid, 9)
    except ProcessLookupError:
        pass
    proc.communicate()


def choose_accelerator(probe_cmd, kvm_device="/dev/kvm", env=None,
                       deadline_s=DEFAULT_PROBE_DEADLINE_S):
    """The accelerator for the guest and why. probe_cmd: the probe's qemu command line without
    the KVM arguments (they are added here), or a function that builds it, called only when a
    probe is needed."""
    env = os.environ if env is None else env
    forced = env.get(ENV_ACCEL, "auto").strip().lower() or "auto"
    if forced not in ("auto", "kvm", "tcg"):
        raise ValueError(f"{ENV_ACCEL}='{env.get(ENV_ACCEL)}' is not one of auto, kvm, tcg")
    if forced == "tcg":
        return Choice("tcg", f"{ENV_ACCEL}=tcg forces software emulation")
    if forced == "kvm":
        return Choice("kvm", f"{ENV_ACCEL}=kvm forces KVM (not probed)")
    if not os.path.exists(kvm_device):
        return Choice("tcg", f"there is no {kvm_device}")
    if not os.access(kvm_device, os.R_OK | os.W_OK):
        return Choice("tcg", f"{kvm_device} is not readable and writable for this user")
    if callable(probe_cmd):
        probe_cmd = probe_cmd()
    cmd = [probe_cmd[0]] + KVM_ARGS + list(probe_cmd[1:])
    worked, what = probe_kvm(cmd, deadline_s)
    if worked:
        return Choice("kvm", what)
    return Choice("tcg", f"{kvm_device} exists but {what}; falling back to software emulation")
