#pragma once
// Shared set-up of the simulated-plant tests: the paper's profile and commands built the way the
// tests need them.

#include "core/model/units.h"
#include "core/plant/plant.h"
#include "core/profile/device_profile.h"
#include "device/sim/simulated_plant.h"

namespace hybridarm::device::test {

inline const core::DeviceProfile& paperProfile() {
  static const core::DeviceProfile profile = core::defaultProfile();
  return profile;
}

inline const core::JointProfile& paperJ2() { return *paperProfile().findJoint("J2"); }

/// One joint, drive disabled, both bundles held by their regulator nodes at pa, pb [kPa].
inline core::CommandFrame setpointCommand(double pa_kpa, double pb_kpa) {
  core::CommandFrame cmd;
  cmd.joint_count = 1;
  cmd.joints[0].bundle_a.mode = core::BundleCommandMode::kPressureSetpoint;
  cmd.joints[0].bundle_a.pressure_setpoint_kpa = pa_kpa;
  cmd.joints[0].bundle_b.mode = core::BundleCommandMode::kPressureSetpoint;
  cmd.joints[0].bundle_b.pressure_setpoint_kpa = pb_kpa;
  return cmd;
}

/// One joint, drive disabled, all valves closed.
inline core::CommandFrame closedCommand() {
  core::CommandFrame cmd;
  cmd.joint_count = 1;
  return cmd;
}

/// The paper's patient-in-charge motion of section 4.1: q0 = 235 deg, qm = 55 deg, omega = t over
/// t = 1 .. 6 s.
inline TargetMotion paperPatientInChargeTarget() {
  TargetMotion t;
  t.kind = TargetKind::kHarmonicSweep;
  t.sweep.q0_rad = core::degToRad(235.0);
  t.sweep.qm_rad = core::degToRad(55.0);
  return t;
}

inline HumanParams activePatient() {
  HumanParams h;
  h.mode = HumanMode::kActivePatient;
  return h;
}

}  // namespace hybridarm::device::test
