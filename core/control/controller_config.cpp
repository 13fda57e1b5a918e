#include "core/control/controller_config.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/model/units.h"

namespace hybridarm::core {
namespace {

std::optional<std::string> outside(std::string_view field, double value, double lo, double hi,
                                   std::string_view unit) {
  if (std::isfinite(value) && value >= lo && value <= hi) return std::nullopt;
  std::ostringstream s;
  s << field << " = " << value << " is outside the allowed range [" << lo << ", " << hi << "] "
    << unit;
  return s.str();
}

std::optional<std::string> checkTrajectory(const TrajectorySpec& t, const JointProfile& joint) {
  const auto& g = joint.params.geometry;
  const double lo = radToDeg(g.range_min_rad);
  const double hi = radToDeg(g.range_max_rad);
  const double w_max = joint.ratings.frequency_max_rad_s;
  const auto in_range = [&](std::string_view field, double q_rad) {
    return outside(field, radToDeg(q_rad), lo, hi, "deg (the joint's range)");
  };
  switch (t.kind) {
    case TrajectoryKind::kHold:
      return in_range("hold position", t.q_from_rad);
    case TrajectoryKind::kMinimumJerk:
      if (auto e = in_range("move start", t.q_from_rad)) return e;
      if (auto e = in_range("move target", t.q_to_rad)) return e;
      return outside("move duration", t.duration_s, 0.05, 3600.0, "s");
    case TrajectoryKind::kHarmonic:
    case TrajectoryKind::kSweep:
      if (auto e = outside("amplitude qm", radToDeg(t.qm_rad), 0.0, 0.5 * (hi - lo), "deg"))
        return e;
      if (auto e = in_range("lowest angle q0 - qm", t.q0_rad - t.qm_rad)) return e;
      if (auto e = in_range("highest angle q0 + qm", t.q0_rad + t.qm_rad)) return e;
      if (auto e = outside("frequency", t.omega_start_rad_s, 0.01, w_max, "rad/s")) return e;
      if (t.kind == TrajectoryKind::kSweep) {
        if (auto e = outside("final frequency", t.omega_end_rad_s, 0.01, w_max, "rad/s")) return e;
      }
      if (auto e = outside("fade-in time", t.fade_in_s, 0.0, 600.0, "s")) return e;
      if (auto e = outside("fade-out time", t.fade_out_s, 0.0, 600.0, "s")) return e;
      return outside("duration", t.duration_s, 0.1, 3600.0, "s");
  }
  return std::nullopt;
}

}  // namespace

std::string_view controlModeName(ControlMode m) {
  switch (m) {
    case ControlMode::kPatientInCharge:
      return "patient";
    case ControlMode::kRobotInCharge:
      return "robot";
    case ControlMode::kAssistResist:
      return "assist";
  }
  return "?";
}

double maxStiffness(ControlMode mode, const ControllerRatings& ratings) noexcept {
  return mode == ControlMode::kPatientInCharge
             ? std::min(kPatientInChargeMaxStiffness, ratings.stiffness_max_nm_per_rad)
             : ratings.stiffness_max_nm_per_rad;
}

std::optional<std::string> checkControllerConfig(const ControllerConfig& c,
                                                 const JointProfile& joint) {
  if (auto e = outside("stiffness Kd", c.stiffness_nm_per_rad, 0.0,
                       maxStiffness(c.mode, joint.ratings), "N m/rad"))
    return e;
  if (auto e = outside("damping Bd", c.damping_nms_per_rad, 0.0,
                       joint.ratings.damping_max_nms_per_rad, "N m s/rad"))
    return e;
  if (auto e = outside("inertia compensation", c.inertia_compensation, 0.0, 1.0, "")) return e;
  if (auto e = outside("blend time", c.blend_time_s, 0.01, 5.0, "s")) return e;
  if (auto e = outside("approach speed", c.approach_speed_rad_s, 0.05, 2.0, "rad/s")) return e;
  if (auto e = outside("arm-weight support", 100.0 * c.arm_support, 0.0, 100.0, "%")) return e;
  if (auto e = outside("load adaptation time", c.load_adaptation_s, 0.0, 5.0, "s")) return e;
  if (auto e = outside("load adaptation bound", c.load_adaptation_max_nm, 0.0, 12.0, "N m"))
    return e;
  if (c.load_adaptation_s > 0.0 && c.mode != ControlMode::kRobotInCharge)
    return std::string("the load adaptation is the calibration's, robot in charge only");
  if (c.observe_friction && c.mode == ControlMode::kRobotInCharge) {
    return std::string(
        "the friction observer is for where the patient leads (patient in charge, assist); robot "
        "in charge leads on its reference");
  }
  if (auto e = outside("resistive viscosity", c.resist.viscous_nms_per_rad, 0.0, 20.0, "N m s/rad"))
    return e;
  if (auto e = outside("resistive torque", c.resist.constant_nm, 0.0, 10.0, "N m")) return e;
  if (auto e =
          outside("resistive velocity band", c.resist.velocity_band_rad_s, 0.001, 1.0, "rad/s"))
    return e;
  const auto& pn = joint.params.pneumatics;
  const double p_max = std::min(pn.bundle_a.max_pressure_kpa, pn.bundle_b.max_pressure_kpa);
  const auto& p = c.pneumatic;
  if (auto e = outside("low-pass cut-off", p.lowpass_hz, 0.01, 20.0, "Hz")) return e;
  if (auto e = outside("co-contraction pressure", p.cocontraction_kpa, 0.0, p_max, "kPa")) return e;
  if (auto e = outside("pressure rate limit", p.rate_limit_kpa_s, 1.0, 5000.0, "kPa/s")) return e;
  if (auto e = outside("pa", p.pa_kpa, 0.0, pn.bundle_a.max_pressure_kpa, "kPa")) return e;
  if (auto e = outside("pb", p.pb_kpa, 0.0, pn.bundle_b.max_pressure_kpa, "kPa")) return e;
  if (p.mode == PneumaticMode::kGravityBalance) {
    if (auto e = outside("balance position q0", radToDeg(p.balance_q0_rad),
                         radToDeg(joint.params.geometry.range_min_rad),
                         radToDeg(joint.params.geometry.range_max_rad), "deg")) {
      return e;
    }
  }
  if (c.mode != ControlMode::kPatientInCharge || c.stiffness_nm_per_rad > 0.0)
    return checkTrajectory(c.trajectory, joint);
  return std::nullopt;
}

double peakTrajectoryVelocity(const TrajectorySpec& t) noexcept {
  switch (t.kind) {
    case TrajectoryKind::kHarmonic:
      return std::abs(t.qm_rad) * std::abs(t.omega_start_rad_s);
    case TrajectoryKind::kSweep:
      return std::abs(t.qm_rad) *
             std::max(std::abs(t.omega_start_rad_s), std::abs(t.omega_end_rad_s));
    default:
      return 0.0;
  }
}

std::optional<std::string> checkMotionAgainstVelocityLimit(const ControllerConfig& c,
                                                           double limit_rad_s) {
  if (c.mode == ControlMode::kPatientInCharge) return std::nullopt;
  const double peak = peakTrajectoryVelocity(c.trajectory);
  if (peak <= limit_rad_s) return std::nullopt;
  return "the motion's peak velocity qm * omega_max = " + std::to_string(peak) +
         " rad/s exceeds the supervisor's joint-velocity limit " + std::to_string(limit_rad_s) +
         " rad/s; lower the amplitude or the frequency, or raise the velocity limit";
}

}  // namespace hybridarm::core
