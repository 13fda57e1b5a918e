#!/usr/bin/env python3
"""The guest runner's choice of accelerator (scripts/qemu-vcan/qemu_accel.py), with fake qemus:
one whose KVM hangs, one that fails at once and one that works. No real KVM needed. #14"""

import os
import stat
import sys
import tempfile
import time
import unittest
from pathlib import Path

sys.dont_write_bytecode = True
sys.path.insert(0, str(Path(__file__).resolve().parents[4] / "scripts/qemu-vcan"))
import qemu_accel  # noqa: E402


def fake_qemu(folder: Path, body: str) -> Path:
    """An executable 'qemu' script; it records its arguments in args.txt beside it."""
    path = folder / "fake-qemu"
    path.write_text("#!/bin/sh\n"
                    f"echo \"$@\" > '{folder}/args.txt'\n" + body)
    path.chmod(path.stat().st_mode | stat.S_IXUSR)
    return path


class ChooseAccelerator(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = Path(self.tmp.name)
        self.kvm = self.dir / "kvm"  # a read-write file standing in for /dev/kvm
        self.kvm.write_text("")

    def tearDown(self):
        self.tmp.cleanup()

    def choose(self, qemu, env=None, deadline_s=2.0, kvm=None):
        return qemu_accel.choose_accelerator([str(qemu), "-kernel", "vmlinuz"],
                                             kvm_device=str(kvm or self.kvm), env=env or {},
                                             deadline_s=deadline_s)

    def test_a_hanging_kvm_costs_the_deadline_and_falls_back_to_tcg(self):
        qemu = fake_qemu(self.dir, "echo 'Booting from ROM..'\nexec sleep 600\n")
        t0 = time.monotonic()
        c = self.choose(qemu, deadline_s=1.5)
        elapsed = time.monotonic() - t0
        self.assertEqual(c.accel, "tcg")
        self.assertIn("did not boot within 1.5 s", c.reason)
        self.assertEqual(c.qemu_args(), [])
        # The deadline plus the time to kill and reap the fake, not the fake's 600 s.
        self.assertGreaterEqual(elapsed, 1.5)
        self.assertLess(elapsed, 1.5 + 2.0)
        self.assertIn("-enable-kvm -cpu host -kernel vmlinuz",
                      (self.dir / "args.txt").read_text())

    def test_a_hanging_kvm_leaves_no_process_behind(self):
        # The fake starts a child of its own, as qemu may: the whole group goes.
        pid_file = self.dir / "child.pid"
        qemu = fake_qemu(self.dir, f"sleep 600 & echo $! > '{pid_file}'\nwait\n")
        self.assertEqual(self.choose(qemu, deadline_s=1.0).accel, "tcg")
        pid = int(pid_file.read_text())
        deadline = time.monotonic() + 5.0
        while time.monotonic() < deadline:
            try:
                os.kill(pid, 0)
            except ProcessLookupError:
                break
            time.sleep(0.05)
        else:
            self.fail(f"the fake qemu's child {pid} still runs after the probe")

    def test_a_kvm_that_fails_at_once_falls_back_to_tcg_with_its_message(self):
        qemu = fake_qemu(self.dir, "echo 'qemu: failed to initialize kvm: No such device' >&2\n"
                                   "exit 1\n")
        t0 = time.monotonic()
        c = self.choose(qemu, deadline_s=5.0)
        self.assertLess(time.monotonic() - t0, 2.0)
        self.assertEqual(c.accel, "tcg")
        self.assertIn("exit 1", c.reason)
        self.assertIn("failed to initialize kvm", c.reason)

    def test_a_kvm_that_boots_the_probe_is_used(self):
        qemu = fake_qemu(self.dir, f"echo 'Linux version 6.1'\necho {qemu_accel.PROBE_MARK}\n")
        c = self.choose(qemu)
        self.assertEqual(c.accel, "kvm")
        self.assertIn("booted on KVM", c.reason)
        self.assertEqual(c.qemu_args(), ["-enable-kvm", "-cpu", "host"])

    def test_a_probe_that_exits_cleanly_without_the_marker_is_not_proof(self):
        qemu = fake_qemu(self.dir, "echo 'Kernel panic'\nexit 0\n")
        self.assertEqual(self.choose(qemu).accel, "tcg")

    def test_no_device_node_means_tcg_without_a_probe(self):
        qemu = fake_qemu(self.dir, f"echo {qemu_accel.PROBE_MARK}\n")
        c = self.choose(qemu, kvm=self.dir / "missing")
        self.assertEqual(c.accel, "tcg")
        self.assertIn("there is no", c.reason)
        self.assertFalse((self.dir / "args.txt").exists(), "the probe ran without a device node")

    @unittest.skipIf(os.geteuid() == 0, "root can read and write any file")
    def test_an_inaccessible_device_node_means_tcg(self):
        self.kvm.chmod(0)
        c = self.choose(fake_qemu(self.dir, f"echo {qemu_accel.PROBE_MARK}\n"))
        self.assertEqual(c.accel, "tcg")
        self.assertIn("not readable and writable", c.reason)

    def test_the_probe_command_is_built_only_when_a_probe_runs(self):
        built = []
        qemu_accel.choose_accelerator(lambda: built.append(1) or ["x"],
                                      kvm_device=str(self.dir / "missing"), env={})
        self.assertEqual(built, [])

    def test_the_environment_forces_either_accelerator_without_a_probe(self):
        qemu = fake_qemu(self.dir, "exec sleep 600\n")
        t0 = time.monotonic()
        tcg = self.choose(qemu, env={qemu_accel.ENV_ACCEL: "tcg"})
        kvm = self.choose(qemu, env={qemu_accel.ENV_ACCEL: "KVM"},
                          kvm=self.dir / "missing")
        self.assertLess(time.monotonic() - t0, 1.0)
        self.assertEqual((tcg.accel, kvm.accel), ("tcg", "kvm"))
        self.assertIn("forces", tcg.reason)
        self.assertIn("forces", kvm.reason)
        self.assertFalse((self.dir / "args.txt").exists())

    def test_an_unknown_override_is_refused_with_the_choices(self):
        with self.assertRaisesRegex(ValueError, "auto, kvm, tcg"):
            self.choose(fake_qemu(self.dir, ""), env={qemu_accel.ENV_ACCEL: "hvf"})


if __name__ == "__main__":
    unittest.main()
