#include "core/session/device_safety_rules.h"

#include <algorithm>
#include <array>

namespace hybridarm::core {
namespace {

// A simulated joint (the plant itself, or behind the emulated CAN nodes) advances exactly one
// period per exchange whatever the wall clock does, so a late cycle cannot move it; on a desktop
// or a shared virtual machine the default (3 late cycles in a row, or a 10 ms gap) would stop
// demonstrations every few seconds. The watchdog stays armed: 25 late cycles in a row or a 250 ms
// stall still fault. Missed or late exchanges of the device keep their default.
constexpr DeviceSafetyRule kSimulatedJointTiming{
    "simulated-joint-timing",
    "the simulated joint advances one period per exchange whatever the wall clock does, so the "
    "cycle-timing watchdog tolerates 25 late cycles in a row and a 250 ms stall",
    25, 250};

constexpr DeviceSafetyRule kDeviceDefaults{
    "device-defaults", "a real exoskeleton keeps every default limit of its profile", 0, 0};

struct RuleEntry {
  DeviceKind device;
  const DeviceSafetyRule* rule;
};

constexpr std::array kRules{RuleEntry{DeviceKind::kSimulated, &kSimulatedJointTiming},
                            RuleEntry{DeviceKind::kEmulatedCan, &kSimulatedJointTiming},
                            RuleEntry{DeviceKind::kCan, &kDeviceDefaults}};

}  // namespace

const DeviceSafetyRule& safetyRuleFor(DeviceKind kind) noexcept {
  for (const RuleEntry& e : kRules) {
    if (e.device == kind) return *e.rule;
  }
  return kDeviceDefaults;
}

SafetyLimits sessionSafetyLimits(const JointProfile& joint, DeviceKind device,
                                 const SafetyOverrides& overrides) {
  SafetyLimits l = defaultSafetyLimits(joint);
  const DeviceSafetyRule& rule = safetyRuleFor(device);
  l.watchdog.max_overrun_cycles = std::max(l.watchdog.max_overrun_cycles, rule.min_overrun_cycles);
  l.watchdog.max_skipped_deadlines =
      std::max(l.watchdog.max_skipped_deadlines, rule.min_skipped_deadlines);
  if (overrides.velocity_limit_rad_s) {
    l.velocity.limit_rad_s = *overrides.velocity_limit_rad_s;
    l.velocity.fault_rad_s = 1.5 * *overrides.velocity_limit_rad_s;
    // The brake reaches the joint torque limit at the fault threshold, as the default's does.
    l.velocity.brake_damping_nms_per_rad =
        l.torque.joint_torque_nm / (l.velocity.fault_rad_s - l.velocity.limit_rad_s);
  }
  validateForJoint(l, joint);
  return l;
}

}  // namespace hybridarm::core
