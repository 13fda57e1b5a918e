#include "core/safety/command_limiter.h"

#include <algorithm>
#include <cmath>

namespace hybridarm::core {
namespace {

// Below this speed the power-flow direction of (16) is taken as at rest (the motor drives): the
// estimate's quantisation noise near standstill (~0.01 rad/s with a 17-bit encoder) must not
// toggle C between eta and 1/eta, a 21 % step in the motor torque. The simulated drive train
// blends C over the same band (docs/simulation.md).
constexpr double kDirectionDeadbandRadS = 0.05;

double directionVelocity(double qd_rad_s) {
  return std::abs(qd_rad_s) < kDirectionDeadbandRadS ? 0.0 : qd_rad_s;
}

bool finiteBundle(const BundleCommand& b) {
  const bool mode_known =
      b.mode == BundleCommandMode::kValves || b.mode == BundleCommandMode::kPressureSetpoint;
  return mode_known && std::isfinite(b.inlet_opening) && std::isfinite(b.exhaust_opening) &&
         std::isfinite(b.pressure_setpoint_kpa);
}

/// Clamps `v` into [lo, hi]; true if it changed.
bool clampInPlace(double& v, double lo, double hi) {
  const double c = std::clamp(v, lo, hi);
  const bool changed = c != v;
  v = c;
  return changed;
}

std::uint32_t clampBundle(BundleCommand& b, double max_kpa) {
  std::uint32_t bits = 0;
  if (b.mode == BundleCommandMode::kValves) {
    const bool inlet = clampInPlace(b.inlet_opening, 0.0, 1.0);
    const bool exhaust = clampInPlace(b.exhaust_opening, 0.0, 1.0);
    if (inlet || exhaust) bits |= limitBit(SafetyLimit::kValveOpening);
  } else if (clampInPlace(b.pressure_setpoint_kpa, 0.0, max_kpa)) {
    bits |= limitBit(SafetyLimit::kPressureSetpoint);
  }
  return bits;
}

/// In a wall zone the bundle that pulls the joint outward keeps at most its present air mass.
std::uint32_t refuseInflation(BundleCommand& b, double measured_kpa) {
  bool changed = false;
  if (b.mode == BundleCommandMode::kValves) {
    changed = b.inlet_opening > 0.0;
    b.inlet_opening = 0.0;
  } else {
    const double cap = std::max(measured_kpa, 0.0);
    changed = b.pressure_setpoint_kpa > cap;
    b.pressure_setpoint_kpa = std::min(b.pressure_setpoint_kpa, cap);
  }
  return changed ? limitBit(SafetyLimit::kWallPneumatic) : 0U;
}

}  // namespace

bool commandWellFormed(const JointCommand& cmd) noexcept {
  return std::isfinite(cmd.motor_torque_nm) && finiteBundle(cmd.bundle_a) &&
         finiteBundle(cmd.bundle_b);
}

CommandLimiter::CommandLimiter(const SafetyLimits& limits, const DriveTrainParams& drive) noexcept
    : range_(limits.range),
      velocity_(limits.velocity),
      torque_(limits.torque),
      pressure_(limits.pressure),
      gear_ratio_(drive.gearRatio()),
      efficiency_(drive.gearhead_efficiency),
      wall_lo_rad_(limits.range.soft_min_rad),
      wall_hi_rad_(limits.range.soft_max_rad) {}

void CommandLimiter::beginRunning(double q_rad) noexcept {
  wall_lo_rad_ = std::clamp(q_rad, range_.hard_min_rad, range_.soft_min_rad);
  wall_hi_rad_ = std::clamp(q_rad, range_.soft_max_rad, range_.hard_max_rad);
}

double CommandLimiter::motorTorqueFor(double joint_torque_nm, double qd_rad_s) const noexcept {
  const double c = efficiencyFunction(
      powerFlowDirection(joint_torque_nm, directionVelocity(qd_rad_s)), efficiency_);
  return motorTorqueFromJoint(joint_torque_nm, c, gear_ratio_);  // (16)
}

double CommandLimiter::brakeTorque(double qd_rad_s, double damping_nms_per_rad,
                                   double motor_limit_nm) const noexcept {
  const double joint_nm = std::clamp(-damping_nms_per_rad * qd_rad_s, -torque_.joint_torque_nm,
                                     torque_.joint_torque_nm);
  double tau = motorTorqueFor(joint_nm, qd_rad_s);
  JointSnapshot s;
  s.qd_rad_s = qd_rad_s;
  static_cast<void>(limitTorque(s, motor_limit_nm, tau));
  return tau;
}

std::uint32_t CommandLimiter::limit(const JointSnapshot& s, double motor_limit_nm,
                                    JointCommand& cmd) noexcept {
  // The ratchet: a wall moved in by beginRunning() follows the joint back to the soft limit,
  // whatever the drive does meanwhile.
  wall_lo_rad_ = std::clamp(s.q_rad, wall_lo_rad_, range_.soft_min_rad);
  wall_hi_rad_ = std::clamp(s.q_rad, range_.soft_max_rad, wall_hi_rad_);
  std::uint32_t bits = 0;
  if (cmd.enable) {
    double tau = cmd.motor_torque_nm;
    bits |= limitWalls(s, tau);
    bits |= limitVelocity(s, tau);
    bits |= limitTorque(s, motor_limit_nm, tau);
    cmd.motor_torque_nm = tau;
  } else {
    // A disabled drive delivers nothing; the supervisor never enables what the controller disabled.
    cmd.motor_torque_nm = 0.0;
  }
  return bits | limitBundles(s, cmd);
}

std::uint32_t CommandLimiter::limitWalls(const JointSnapshot& s, double& tau) noexcept {
  std::uint32_t bits = 0;
  if (s.q_rad < range_.soft_min_rad) {
    // Outward torque fades out across the wall zone and is gone at the hard limit.
    const double depth =
        (range_.soft_min_rad - s.q_rad) / (range_.soft_min_rad - range_.hard_min_rad);
    if (tau < 0.0) tau *= std::clamp(1.0 - depth, 0.0, 1.0);
    const double spring = wallSpringTorque(range_, wall_lo_rad_ - s.q_rad);
    const double push = spring + range_.wall_damping_nms_per_rad * std::max(-s.qd_rad_s, 0.0);
    tau += motorTorqueFor(push, s.qd_rad_s);
    bits |= limitBit(SafetyLimit::kSoftWallLower);
  } else if (s.q_rad > range_.soft_max_rad) {
    const double depth =
        (s.q_rad - range_.soft_max_rad) / (range_.hard_max_rad - range_.soft_max_rad);
    if (tau > 0.0) tau *= std::clamp(1.0 - depth, 0.0, 1.0);
    const double spring = wallSpringTorque(range_, s.q_rad - wall_hi_rad_);
    const double push = -(spring + range_.wall_damping_nms_per_rad * std::max(s.qd_rad_s, 0.0));
    tau += motorTorqueFor(push, s.qd_rad_s);
    bits |= limitBit(SafetyLimit::kSoftWallUpper);
  }
  return bits;
}

std::uint32_t CommandLimiter::limitVelocity(const JointSnapshot& s, double& tau) const noexcept {
  const double speed = std::abs(s.qd_rad_s);
  if (speed <= velocity_.limit_rad_s) return 0;
  const double dir = std::copysign(1.0, s.qd_rad_s);
  if (tau * dir > 0.0) tau = 0.0;
  const double brake = -dir * velocity_.brake_damping_nms_per_rad * (speed - velocity_.limit_rad_s);
  tau += motorTorqueFor(brake, s.qd_rad_s);
  return limitBit(SafetyLimit::kVelocity);
}

std::uint32_t CommandLimiter::limitTorque(const JointSnapshot& s, double motor_limit_nm,
                                          double& tau) const noexcept {
  std::uint32_t bits = 0;
  // |Qe| <= L with Qe = Qm n / C: braking (C = eta) the same motor torque puts more on the
  // joint and on the gearhead than driving (C = 1 / eta).
  const double c =
      efficiencyFunction(powerFlowDirection(tau, directionVelocity(s.qd_rad_s)), efficiency_);
  const double by_joint = torque_.joint_torque_nm * c / gear_ratio_;
  if (std::abs(tau) > by_joint) {
    tau = std::copysign(by_joint, tau);
    bits |= limitBit(SafetyLimit::kJointTorque);
  }
  if (std::abs(tau) > torque_.motor_peak_nm) {
    tau = std::copysign(torque_.motor_peak_nm, tau);
    bits |= limitBit(SafetyLimit::kMotorPeak);
  }
  if (std::abs(tau) > motor_limit_nm) {
    tau = std::copysign(motor_limit_nm, tau);
    bits |= limitBit(SafetyLimit::kMotorThermal);
  }
  return bits;
}

std::uint32_t CommandLimiter::limitBundles(const JointSnapshot& s,
                                           JointCommand& cmd) const noexcept {
  // Set-points stay a hysteresis below the relief threshold: a node regulating at the maximum
  // would trip the relief on its sensor's noise alone.
  const double h = pressure_.relief_hysteresis_kpa;
  std::uint32_t bits = clampBundle(cmd.bundle_a, pressure_.max_a_kpa - h) |
                       clampBundle(cmd.bundle_b, pressure_.max_b_kpa - h);
  // (3) Qp = (Pb - Pa) r: bundle a pulls towards q_min, bundle b towards q_max.
  if (s.q_rad < range_.soft_min_rad) bits |= refuseInflation(cmd.bundle_a, s.pa_kpa);
  if (s.q_rad > range_.soft_max_rad) bits |= refuseInflation(cmd.bundle_b, s.pb_kpa);
  return bits;
}

std::uint32_t CommandLimiter::relieve(double pa_kpa, double pb_kpa, JointCommand& cmd) noexcept {
  std::uint32_t bits = 0;
  const std::array<double, 2> p{pa_kpa, pb_kpa};
  const std::array<double, 2> max{pressure_.max_a_kpa, pressure_.max_b_kpa};
  const std::array<BundleCommand*, 2> bundle{&cmd.bundle_a, &cmd.bundle_b};
  const std::array<SafetyLimit, 2> bit{SafetyLimit::kPressureReliefA,
                                       SafetyLimit::kPressureReliefB};
  for (std::size_t i = 0; i < 2; ++i) {
    if (!std::isfinite(p[i])) continue;
    if (p[i] > max[i]) relieving_[i] = true;
    if (p[i] < max[i] - pressure_.relief_hysteresis_kpa) relieving_[i] = false;
    if (!relieving_[i]) continue;
    *bundle[i] = {BundleCommandMode::kValves, 0.0, pressure_.relief_exhaust_opening, 0.0};
    bits |= limitBit(bit[i]);
  }
  return bits;
}

}  // namespace hybridarm::core
