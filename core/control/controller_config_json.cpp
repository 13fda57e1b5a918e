#include "core/control/controller_config_json.h"

#include <nlohmann/json.hpp>

#include <cmath>

namespace hybridarm::core {
namespace {

// JSON has no NaN or infinity: the record keeps null rather than failing.
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

NamedValue named(std::string name, const nlohmann::json& value) {
  return {std::move(name), value.dump()};
}

}  // namespace

std::string_view modeRecordName(ControlMode mode) noexcept {
  switch (mode) {
    case ControlMode::kPatientInCharge:
      return "patient_in_charge";
    case ControlMode::kRobotInCharge:
      return "robot_in_charge";
    case ControlMode::kAssistResist:
      return "assist_resist";
  }
  return "?";
}

std::string_view trajectoryRecordName(TrajectoryKind kind) noexcept {
  switch (kind) {
    case TrajectoryKind::kHold:
      return "hold";
    case TrajectoryKind::kHarmonic:
      return "harmonic";
    case TrajectoryKind::kSweep:
      return "sweep";
    case TrajectoryKind::kMinimumJerk:
      return "minimum_jerk";
  }
  return "?";
}

std::string_view pneumaticRecordName(PneumaticMode mode) noexcept {
  switch (mode) {
    case PneumaticMode::kLowFrequency:
      return "low_frequency";
    case PneumaticMode::kGravityBalance:
      return "gravity_balance";
    case PneumaticMode::kFixed:
      return "fixed";
  }
  return "?";
}

std::vector<NamedValue> flattenConfig(const ControllerConfig& c) {
  const auto& t = c.trajectory;
  const auto& p = c.pneumatic;
  return {
      named("controller.mode", modeRecordName(c.mode)),
      named("controller.stiffness_nm_per_rad", number(c.stiffness_nm_per_rad)),
      named("controller.damping_nms_per_rad", number(c.damping_nms_per_rad)),
      named("controller.trajectory.kind", trajectoryRecordName(t.kind)),
      named("controller.trajectory.q0_rad", number(t.q0_rad)),
      named("controller.trajectory.qm_rad", number(t.qm_rad)),
      named("controller.trajectory.omega_start_rad_s", number(t.omega_start_rad_s)),
      named("controller.trajectory.omega_end_rad_s", number(t.omega_end_rad_s)),
      named("controller.trajectory.duration_s", number(t.duration_s)),
      named("controller.trajectory.q_from_rad", number(t.q_from_rad)),
      named("controller.trajectory.q_to_rad", number(t.q_to_rad)),
      named("controller.trajectory.fade_in_s", number(t.fade_in_s)),
      named("controller.trajectory.fade_out_s", number(t.fade_out_s)),
      named("controller.resist.viscous_nms_per_rad", number(c.resist.viscous_nms_per_rad)),
      named("controller.resist.constant_nm", number(c.resist.constant_nm)),
      named("controller.resist.velocity_band_rad_s", number(c.resist.velocity_band_rad_s)),
      named("controller.use_arm_load", c.use_arm_load),
      named("controller.arm_support", number(c.arm_support)),
      named("controller.inertia_compensation", number(c.inertia_compensation)),
      named("controller.observe_friction", c.observe_friction),
      named("controller.pneumatic.mode", pneumaticRecordName(p.mode)),
      named("controller.pneumatic.lowpass_hz", number(p.lowpass_hz)),
      named("controller.pneumatic.cocontraction_kpa", number(p.cocontraction_kpa)),
      named("controller.pneumatic.rate_limit_kpa_s", number(p.rate_limit_kpa_s)),
      named("controller.pneumatic.balance_q0_rad", number(p.balance_q0_rad)),
      named("controller.pneumatic.pa_kpa", number(p.pa_kpa)),
      named("controller.pneumatic.pb_kpa", number(p.pb_kpa)),
      named("controller.blend_time_s", number(c.blend_time_s)),
      named("controller.approach_speed_rad_s", number(c.approach_speed_rad_s)),
      named("controller.load_adaptation_s", number(c.load_adaptation_s)),
      named("controller.load_adaptation_max_nm", number(c.load_adaptation_max_nm)),
  };
}

nlohmann::json controllerConfigJson(const ControllerConfig& config) {
  nlohmann::json o = nlohmann::json::object();
  for (const NamedValue& v : flattenConfig(config)) o[v.name] = nlohmann::json::parse(v.json);
  return o;
}

std::vector<ConfigChange> diffConfigs(const ControllerConfig& before,
                                      const ControllerConfig& after) {
  const auto a = flattenConfig(before);
  const auto b = flattenConfig(after);
  std::vector<ConfigChange> out;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
    if (a[i].json != b[i].json) out.push_back({b[i].name, a[i].json, b[i].json});
  }
  return out;
}

}  // namespace hybridarm::core
