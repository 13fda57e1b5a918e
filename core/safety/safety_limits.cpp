#include "core/safety/safety_limits.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

#include "core/model/units.h"

namespace hybridarm::core {
namespace {

// Project choices, each argued in docs/safety.md ("Defaults").
constexpr double kSoftMarginDeg = 10.0;
constexpr double kHardMarginDeg = 1.0;
constexpr double kWallOnsetDeg = 4.0;
constexpr double kVelocityLimitRadS = std::numbers::pi;  // 180 deg/s
constexpr double kVelocityFaultFactor = 1.5;
constexpr double kVelocityFilterHz = 50.0;
constexpr double kPeakDurationS = 2.0;
constexpr double kThermalRelease = 0.5;
constexpr double kDriveFollowFraction = 0.1;
constexpr std::uint32_t kDriveFollowCycles = 10;
constexpr double kReliefHysteresisKpa = 20.0;
constexpr double kPressureFaultFraction = 0.1;
constexpr double kAngleMarginDeg = 5.0;
constexpr double kPressureMinKpa = -50.0;
constexpr double kPressureMaxFactor = 1.5;
constexpr double kMaxAngleRateRadS = 50.0;
constexpr double kMaxPressureRateKpaS = 50000.0;
constexpr std::uint32_t kFrozenCycles = 100;
constexpr double kFrozenTorqueNm = 0.05;
constexpr std::uint32_t kStaleCycles = 3;
constexpr std::uint32_t kArmPlausibleFrames = 10;
constexpr std::uint32_t kMaxBadExchanges = 3;
constexpr std::uint32_t kMaxOverrunCycles = 3;
constexpr std::uint32_t kMaxSkippedDeadlines = 10;
constexpr double kBrakeTimeS = 2.0;
constexpr double kStillTimeS = 0.1;
constexpr double kStoppedVelocityRadS = 0.05;
constexpr double kBrakeSaturationRadS = 1.0;
constexpr double kRampTimeS = 0.2;
constexpr double kHoldTimeS = 3.0;
constexpr double kVentOpening = 0.05;
constexpr double kInteractionFilterHz = 40.0;

std::string describe(std::string_view field, double value) {
  std::ostringstream s;
  s.precision(10);
  s << "SafetyLimits." << field << " = " << value;
  return s.str();
}

void require(bool ok, std::string_view field, double value, std::string_view allowed) {
  if (!ok)
    throw std::invalid_argument(describe(field, value) + ": must be " + std::string(allowed));
}

void positive(std::string_view field, double v) {
  require(std::isfinite(v) && v > 0.0, field, v, "finite and > 0");
}
void finite(std::string_view field, double v) { require(std::isfinite(v), field, v, "finite"); }
void fraction(std::string_view field, double v) {
  require(std::isfinite(v) && v > 0.0 && v <= 1.0, field, v, "in (0, 1]");
}
void atLeastOne(std::string_view field, std::uint32_t v) {
  require(v >= 1, field, static_cast<double>(v), ">= 1");
}

void validateRange(const RangeLimits& r) {
  finite("range.hard_min_rad", r.hard_min_rad);
  finite("range.soft_min_rad", r.soft_min_rad);
  finite("range.soft_max_rad", r.soft_max_rad);
  finite("range.hard_max_rad", r.hard_max_rad);
  require(r.soft_min_rad > r.hard_min_rad, "range.soft_min_rad", r.soft_min_rad,
          "> range.hard_min_rad");
  require(r.soft_max_rad > r.soft_min_rad, "range.soft_max_rad", r.soft_max_rad,
          "> range.soft_min_rad");
  require(r.hard_max_rad > r.soft_max_rad, "range.hard_max_rad", r.hard_max_rad,
          "> range.soft_max_rad");
  positive("range.wall_stiffness_nm_per_rad", r.wall_stiffness_nm_per_rad);
  require(std::isfinite(r.wall_damping_nms_per_rad) && r.wall_damping_nms_per_rad >= 0.0,
          "range.wall_damping_nms_per_rad", r.wall_damping_nms_per_rad, "finite and >= 0");
  const double zone = std::min(r.soft_min_rad - r.hard_min_rad, r.hard_max_rad - r.soft_max_rad);
  require(std::isfinite(r.wall_onset_rad) && r.wall_onset_rad >= 0.0 && r.wall_onset_rad < zone,
          "range.wall_onset_rad", r.wall_onset_rad,
          ">= 0 and less than the narrower wall zone (soft to hard limit)");
}

void validateVelocity(const VelocityLimits& v) {
  positive("velocity.limit_rad_s", v.limit_rad_s);
  positive("velocity.fault_rad_s", v.fault_rad_s);
  require(v.fault_rad_s > v.limit_rad_s, "velocity.fault_rad_s", v.fault_rad_s,
          "> velocity.limit_rad_s");
  require(std::isfinite(v.brake_damping_nms_per_rad) && v.brake_damping_nms_per_rad >= 0.0,
          "velocity.brake_damping_nms_per_rad", v.brake_damping_nms_per_rad, "finite and >= 0");
  positive("velocity.filter_cutoff_hz", v.filter_cutoff_hz);
}

void validateTorque(const TorqueLimits& t) {
  positive("torque.motor_nominal_nm", t.motor_nominal_nm);
  positive("torque.motor_peak_nm", t.motor_peak_nm);
  require(t.motor_peak_nm >= t.motor_nominal_nm, "torque.motor_peak_nm", t.motor_peak_nm,
          ">= torque.motor_nominal_nm");
  positive("torque.motor_peak_duration_s", t.motor_peak_duration_s);
  fraction("torque.thermal_release_fraction", t.thermal_release_fraction);
  positive("torque.joint_torque_nm", t.joint_torque_nm);
  positive("torque.drive_follow_margin_nm", t.drive_follow_margin_nm);
  atLeastOne("torque.drive_follow_cycles", t.drive_follow_cycles);
}

void validatePressure(const PressureLimits& p) {
  positive("pressure.max_a_kpa", p.max_a_kpa);
  positive("pressure.max_b_kpa", p.max_b_kpa);
  positive("pressure.relief_hysteresis_kpa", p.relief_hysteresis_kpa);
  require(p.relief_hysteresis_kpa < std::min(p.max_a_kpa, p.max_b_kpa),
          "pressure.relief_hysteresis_kpa", p.relief_hysteresis_kpa,
          "< the smaller maximum pressure");
  positive("pressure.fault_margin_kpa", p.fault_margin_kpa);
  fraction("pressure.relief_exhaust_opening", p.relief_exhaust_opening);
}

void validatePlausibility(const PlausibilityLimits& p, const PressureLimits& pressure) {
  positive("plausibility.angle_margin_rad", p.angle_margin_rad);
  require(std::isfinite(p.pressure_min_kpa) && p.pressure_min_kpa <= 0.0,
          "plausibility.pressure_min_kpa", p.pressure_min_kpa, "finite and <= 0");
  const double highest =
      std::max(pressure.max_a_kpa, pressure.max_b_kpa) + pressure.fault_margin_kpa;
  require(std::isfinite(p.pressure_max_kpa) && p.pressure_max_kpa > highest,
          "plausibility.pressure_max_kpa", p.pressure_max_kpa,
          "finite and above the over-pressure fault threshold");
  positive("plausibility.max_angle_rate_rad_s", p.max_angle_rate_rad_s);
  positive("plausibility.max_pressure_rate_kpa_s", p.max_pressure_rate_kpa_s);
  atLeastOne("plausibility.frozen_cycles", p.frozen_cycles);
  positive("plausibility.frozen_torque_nm", p.frozen_torque_nm);
  positive("plausibility.position_disagreement_rad", p.position_disagreement_rad);
  atLeastOne("plausibility.stale_cycles", p.stale_cycles);
  atLeastOne("plausibility.arm_plausible_frames", p.arm_plausible_frames);
}

void validatePneumaticHold(const PneumaticHoldLimits& ph) {
  positive("pneumatic_hold.still_velocity_rad_s", ph.still_velocity_rad_s);
  require(std::isfinite(ph.settle_s) && ph.settle_s >= 0.0, "pneumatic_hold.settle_s", ph.settle_s,
          "finite and >= 0");
  positive("pneumatic_hold.window_s", ph.window_s);
  positive("pneumatic_hold.max_valve_activity_s", ph.max_valve_activity_s);
  require(ph.max_valve_activity_s < 2.0 * ph.window_s, "pneumatic_hold.max_valve_activity_s",
          ph.max_valve_activity_s, "< 2 x pneumatic_hold.window_s (both valves open throughout)");
  atLeastOne("pneumatic_hold.windows", ph.windows);
}

void validateWatchdog(const WatchdogLimits& w) {
  atLeastOne("watchdog.max_bad_exchanges", w.max_bad_exchanges);
  atLeastOne("watchdog.max_overrun_cycles", w.max_overrun_cycles);
  atLeastOne("watchdog.max_skipped_deadlines", w.max_skipped_deadlines);
  positive("watchdog.window_s", w.window_s);
  atLeastOne("watchdog.max_bad_in_window", w.max_bad_in_window);
  atLeastOne("watchdog.max_overruns_in_window", w.max_overruns_in_window);
  require(std::isfinite(w.operator_lease_s) && w.operator_lease_s >= 0.0,
          "watchdog.operator_lease_s", w.operator_lease_s,
          "finite and >= 0 (0: no operator lease, the simulation clock)");
}

void validateInteraction(const InteractionLimits& i, const TorqueLimits& t) {
  require(std::isfinite(i.yield_nm) && i.yield_nm > 0.0 && i.yield_nm <= t.joint_torque_nm,
          "interaction.yield_nm", i.yield_nm, "in (0, torque.joint_torque_nm]");
  require(std::isfinite(i.stop_nm) && i.stop_nm > i.yield_nm, "interaction.stop_nm", i.stop_nm,
          "finite and above interaction.yield_nm");
  positive("interaction.persist_s", i.persist_s);
  positive("interaction.filter_hz", i.filter_hz);
}

void validateSafeState(const SafeStateParams& s) {
  require(std::isfinite(s.brake_time_s) && s.brake_time_s >= 0.0 && s.brake_time_s <= 5.0,
          "safe_state.brake_time_s", s.brake_time_s, "in [0, 5]");
  require(std::isfinite(s.brake_damping_nms_per_rad) && s.brake_damping_nms_per_rad >= 0.0,
          "safe_state.brake_damping_nms_per_rad", s.brake_damping_nms_per_rad, "finite and >= 0");
  positive("safe_state.stopped_velocity_rad_s", s.stopped_velocity_rad_s);
  require(
      std::isfinite(s.still_time_s) && s.still_time_s >= 0.0 && s.still_time_s <= s.brake_time_s,
      "safe_state.still_time_s", s.still_time_s, "in [0, safe_state.brake_time_s]");
  const auto reaction = static_cast<std::uint8_t>(s.emergency_stop);
  require(reaction <= static_cast<std::uint8_t>(EmergencyStopReaction::kCutMotor),
          "safe_state.emergency_stop", reaction, "kBrakeThenRamp or kCutMotor");
  positive("safe_state.ramp_time_s", s.ramp_time_s);
  require(std::isfinite(s.hold_time_s) && s.hold_time_s >= 0.0, "safe_state.hold_time_s",
          s.hold_time_s, "finite and >= 0");
  fraction("safe_state.vent_exhaust_opening", s.vent_exhaust_opening);
}

}  // namespace

double wallSpringTorque(const RangeLimits& range, double depth_rad) noexcept {
  if (!(depth_rad > 0.0)) return 0.0;
  const double k = range.wall_stiffness_nm_per_rad;
  const double d = range.wall_onset_rad;
  if (depth_rad >= d) return k * (depth_rad - 0.5 * d);
  return k * depth_rad * depth_rad / (2.0 * d);
}

double equalEnergyWallStiffness(double max_torque_nm, double zone_rad, double onset_rad) noexcept {
  // With F = max_torque, Z = zone, d = onset and the cap reached at x1 = d/2 + F/K (in [d, Z]),
  // the stored energy is K d^2/24 + F Z - F d/2 - F^2/(2K); equal to F Z / 2 when
  // K^2 d^2 + 12 F (Z - d) K - 12 F^2 = 0, whose positive root is below.
  const double f = max_torque_nm;
  const double z = zone_rad;
  const double d = onset_rad;
  if (!(d > 0.0)) return f / z;
  const double r = z - d;
  // 6 F / d^2 (sqrt(r^2 + d^2/3) - r), written without the cancellation for a small onset.
  return 2.0 * f / (std::sqrt(r * r + d * d / 3.0) + r);
}

namespace {

TorqueLimits defaultTorqueLimits(const DriveTrainParams& d) {
  TorqueLimits t;
  // The joint torque the transmission is rated for: the gearhead's output limit through the belt.
  t.joint_torque_nm = d.gearhead_max_output_torque_nm * d.belt_ratio;
  t.motor_nominal_nm = d.motor_nominal_torque_nm;
  t.motor_peak_nm = std::min(d.motor_peak_torque_nm, d.gearheadLimitedMotorTorqueNm());
  t.motor_peak_duration_s = kPeakDurationS;
  t.thermal_release_fraction = kThermalRelease;
  t.drive_follow_margin_nm = kDriveFollowFraction * t.motor_peak_nm;
  t.drive_follow_cycles = kDriveFollowCycles;
  return t;
}

RangeLimits defaultRangeLimits(const JointProfile& joint, double joint_torque_nm) {
  const JointGeometry& g = joint.params.geometry;
  const DriveTrainParams& d = joint.params.drive_train;
  const double n = d.gearRatio();
  const double soft = degToRad(kSoftMarginDeg);
  const double hard = degToRad(kHardMarginDeg);
  RangeLimits r{g.range_min_rad + soft,
                g.range_max_rad - soft,
                g.range_min_rad + hard,
                g.range_max_rad - hard,
                0.0,
                0.0};
  // The wall starts soft (its stiffness rises from zero over the onset) and then stiffens, so that
  // up to the hard limit it stores what a linear spring reaching the joint torque limit at the
  // hard limit would; damped critically for that linear spring with the heaviest load
  // (exoskeleton + arm) and the motor's inertia reflected through n.
  const double linear_stiffness = joint_torque_nm / (soft - hard);
  r.wall_onset_rad = degToRad(kWallOnsetDeg);
  r.wall_stiffness_nm_per_rad =
      equalEnergyWallStiffness(joint_torque_nm, soft - hard, r.wall_onset_rad);
  const double inertia = joint.loads.exoskeleton_with_arm.inertia_kgm2 +
                         (d.rotor_inertia_kgm2 + d.gearhead_inertia_kgm2) * n * n;
  r.wall_damping_nms_per_rad = 2.0 * std::sqrt(linear_stiffness * inertia);
  return r;
}

PlausibilityLimits defaultPlausibility(double max_pressure_kpa, const ProfileSafety& safety) {
  PlausibilityLimits p;
  p.angle_margin_rad = degToRad(kAngleMarginDeg);
  p.pressure_min_kpa = kPressureMinKpa;
  p.pressure_max_kpa = kPressureMaxFactor * max_pressure_kpa;
  p.max_angle_rate_rad_s = kMaxAngleRateRadS;
  p.max_pressure_rate_kpa_s = kMaxPressureRateKpaS;
  p.frozen_cycles = kFrozenCycles;
  p.frozen_torque_nm = kFrozenTorqueNm;
  p.stale_cycles = kStaleCycles;
  p.arm_plausible_frames = kArmPlausibleFrames;
  p.position_disagreement_rad = safety.position_disagreement_rad;
  return p;
}

SafeStateParams defaultSafeState(double joint_torque_nm) {
  SafeStateParams s;
  // The brake saturates the joint torque limit from 1 rad/s: with the heaviest load the time
  // constant J / D is 43 ms; it stays on until the arm has settled on its held pneumatic balance
  // (docs/safety.md "The e-stop").
  s.brake_time_s = kBrakeTimeS;
  s.still_time_s = kStillTimeS;
  s.brake_damping_nms_per_rad = joint_torque_nm / kBrakeSaturationRadS;
  s.stopped_velocity_rad_s = kStoppedVelocityRadS;
  s.ramp_time_s = kRampTimeS;
  s.hold_time_s = kHoldTimeS;
  s.vent_exhaust_opening = kVentOpening;
  s.emergency_stop = EmergencyStopReaction::kBrakeThenRamp;
  return s;
}

}  // namespace

SafetyLimits defaultSafetyLimits(const JointProfile& joint, const ProfileSafety& safety) {
  SafetyLimits l;
  l.torque = defaultTorqueLimits(joint.params.drive_train);
  l.range = defaultRangeLimits(joint, l.torque.joint_torque_nm);
  // The profile's rating bounds the default too (#16), not only what a session may set.
  l.velocity.limit_rad_s = std::min(kVelocityLimitRadS, safety.velocity_limit_max_rad_s);
  l.velocity.fault_rad_s = kVelocityFaultFactor * l.velocity.limit_rad_s;
  // The brake reaches the joint torque limit at the fault threshold.
  l.velocity.brake_damping_nms_per_rad =
      l.torque.joint_torque_nm / (l.velocity.fault_rad_s - l.velocity.limit_rad_s);
  l.velocity.filter_cutoff_hz = kVelocityFilterHz;
  const auto& pn = joint.params.pneumatics;
  l.pressure.max_a_kpa = pn.bundle_a.max_pressure_kpa;
  l.pressure.max_b_kpa = pn.bundle_b.max_pressure_kpa;
  l.pressure.relief_hysteresis_kpa = kReliefHysteresisKpa;
  l.pressure.fault_margin_kpa =
      kPressureFaultFraction * std::max(l.pressure.max_a_kpa, l.pressure.max_b_kpa);
  l.pressure.relief_exhaust_opening = 1.0;
  l.plausibility =
      defaultPlausibility(std::max(l.pressure.max_a_kpa, l.pressure.max_b_kpa), safety);
  l.watchdog = {kMaxBadExchanges,
                kMaxOverrunCycles,
                kMaxSkippedDeadlines,
                safety.watchdog_window_s,
                safety.watchdog_bad_exchanges_per_window,
                safety.watchdog_overruns_per_window,
                safety.operator_lease_s};
  l.safe_state = defaultSafeState(l.torque.joint_torque_nm);
  l.interaction = {safety.interaction_yield_nm, safety.interaction_stop_nm,
                   safety.interaction_persist_s, kInteractionFilterHz};
  return l;
}

void validate(const SafetyLimits& l) {
  validateRange(l.range);
  validateVelocity(l.velocity);
  validateTorque(l.torque);
  validatePressure(l.pressure);
  validatePlausibility(l.plausibility, l.pressure);
  validateWatchdog(l.watchdog);
  validatePneumaticHold(l.pneumatic_hold);
  validateSafeState(l.safe_state);
  validateInteraction(l.interaction, l.torque);
}

void validateForJoint(const SafetyLimits& l, const JointProfile& joint) {
  validate(l);
  const JointGeometry& g = joint.params.geometry;
  const DriveTrainParams& d = joint.params.drive_train;
  require(l.range.hard_min_rad >= g.range_min_rad, "range.hard_min_rad", l.range.hard_min_rad,
          ">= the joint's range_min_rad");
  require(l.range.hard_max_rad <= g.range_max_rad, "range.hard_max_rad", l.range.hard_max_rad,
          "<= the joint's range_max_rad");
  require(l.torque.motor_nominal_nm <= d.motor_nominal_torque_nm, "torque.motor_nominal_nm",
          l.torque.motor_nominal_nm, "<= the profile's motor_nominal_torque_nm");
  const double peak = std::min(d.motor_peak_torque_nm, d.gearheadLimitedMotorTorqueNm());
  require(l.torque.motor_peak_nm <= peak, "torque.motor_peak_nm", l.torque.motor_peak_nm,
          "<= min(the drive's peak, the gearhead-limited motor torque)");
  require(l.torque.joint_torque_nm <= d.gearhead_max_output_torque_nm * d.belt_ratio,
          "torque.joint_torque_nm", l.torque.joint_torque_nm,
          "<= the gearhead's maximum output torque times the belt ratio");
  require(l.pressure.max_a_kpa <= joint.params.pneumatics.bundle_a.max_pressure_kpa,
          "pressure.max_a_kpa", l.pressure.max_a_kpa, "<= bundle a's max_pressure_kpa");
  require(l.pressure.max_b_kpa <= joint.params.pneumatics.bundle_b.max_pressure_kpa,
          "pressure.max_b_kpa", l.pressure.max_b_kpa, "<= bundle b's max_pressure_kpa");
}

}  // namespace hybridarm::core
