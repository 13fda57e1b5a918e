#include "core/session/device_safety_rules.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace hybridarm::core {
namespace {

// A simulated joint (the plant itself, or behind the emulated CAN nodes) advances exactly one
// period per exchange whatever the wall clock does, so a late cycle cannot move it; on a desktop
// or a shared virtual machine the default (3 late cycles in a row, or a 10 ms gap) would stop
// demonstrations every few seconds. The watchdog stays armed: 25 late cycles in a row or a 250 ms
// stall still fault, and 250 late cycles in any one window. Missed or late exchanges of the
// device keep their default.
constexpr DeviceSafetyRule kSimulatedJointTiming{
    "simulated-joint-timing",
    "the simulated joint advances one period per exchange whatever the wall clock does, so the "
    "cycle-timing watchdog tolerates 25 late cycles in a row, a 250 ms stall and 250 late cycles "
    "in a window",
    25, 250, 250};

constexpr DeviceSafetyRule kDeviceDefaults{
    "device-defaults", "a real exoskeleton keeps every default limit of its profile", 0, 0, 0};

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

namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

std::string fixed(double value, int decimals) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

void applyVelocityOverride(SafetyLimits& l, const ProfileSafety& ceiling, double limit_rad_s) {
  if (!std::isfinite(limit_rad_s) || limit_rad_s <= 0.0 ||
      limit_rad_s > ceiling.velocity_limit_max_rad_s) {
    throw std::invalid_argument("velocity limit " + fixed(limit_rad_s * kRadToDeg, 1) +
                                " deg/s: allowed above 0 and at most " +
                                fixed(ceiling.velocity_limit_max_rad_s * kRadToDeg, 1) +
                                " deg/s, the profile's velocity_limit_max_deg_s");
  }
  l.velocity.limit_rad_s = limit_rad_s;
  l.velocity.fault_rad_s = 1.5 * limit_rad_s;
  // The brake reaches the joint torque limit at the fault threshold, as the default's does.
  l.velocity.brake_damping_nms_per_rad =
      l.torque.joint_torque_nm / (l.velocity.fault_rad_s - l.velocity.limit_rad_s);
}

void applyInteractionOverride(SafetyLimits& l, const ProfileSafety& ceiling, double yield_nm) {
  constexpr double kMinYieldNm = 0.5;
  if (!std::isfinite(yield_nm) || yield_nm < kMinYieldNm ||
      yield_nm > ceiling.interaction_yield_nm) {
    throw std::invalid_argument("interaction limit " + fixed(yield_nm, 2) + " N m: allowed " +
                                fixed(kMinYieldNm, 1) + " .. " +
                                fixed(ceiling.interaction_yield_nm, 2) +
                                " N m, the profile's interaction_yield_nm");
  }
  l.interaction.yield_nm = yield_nm;
}

}  // namespace

SafetyLimits sessionSafetyLimits(const DeviceProfile& profile, DeviceKind device,
                                 const SafetyOverrides& overrides) {
  const JointProfile& joint = profile.drivenJoint();
  SafetyLimits l = defaultSafetyLimits(joint, profile.safety);
  const DeviceSafetyRule& rule = safetyRuleFor(device);
  l.watchdog.max_overrun_cycles = std::max(l.watchdog.max_overrun_cycles, rule.min_overrun_cycles);
  l.watchdog.max_skipped_deadlines =
      std::max(l.watchdog.max_skipped_deadlines, rule.min_skipped_deadlines);
  l.watchdog.max_overruns_in_window =
      std::max(l.watchdog.max_overruns_in_window, rule.min_overruns_in_window);
  if (overrides.velocity_limit_rad_s) {
    applyVelocityOverride(l, profile.safety, *overrides.velocity_limit_rad_s);
  }
  if (overrides.interaction_yield_nm) {
    applyInteractionOverride(l, profile.safety, *overrides.interaction_yield_nm);
  }
  validateForJoint(l, joint);
  return l;
}

}  // namespace hybridarm::core
