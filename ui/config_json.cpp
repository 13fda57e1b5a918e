#include "ui/config_json.h"

#include <QCoreApplication>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QJsonValue>

#include <cmath>
#include <numbers>

#include "core/control/trajectory.h"
#include "core/model/units.h"

namespace hybridarm::ui {
namespace {

std::string number(double v) {
  // JSON has no NaN or infinity; the record keeps them as strings rather than failing.
  if (!std::isfinite(v)) return "\"" + std::to_string(v) + "\"";
  return QString::number(v, 'g', 17).toStdString();
}

constexpr double kTwoPi = 2.0 * std::numbers::pi;

std::string text(std::string_view v) { return "\"" + std::string(v) + "\""; }

std::string_view trajectoryName(core::TrajectoryKind k) {
  switch (k) {
    case core::TrajectoryKind::kHold:
      return "hold";
    case core::TrajectoryKind::kHarmonic:
      return "harmonic";
    case core::TrajectoryKind::kSweep:
      return "sweep";
    case core::TrajectoryKind::kMinimumJerk:
      return "minimum_jerk";
  }
  return "?";
}

std::string_view pneumaticName(core::PneumaticMode m) {
  switch (m) {
    case core::PneumaticMode::kLowFrequency:
      return "low_frequency";
    case core::PneumaticMode::kGravityBalance:
      return "gravity_balance";
    case core::PneumaticMode::kFixed:
      return "fixed";
  }
  return "?";
}

}  // namespace

core::ControllerConfig defaultConfigFor(core::ControlMode mode) {
  core::ControllerConfig c;
  c.mode = mode;
  c.trajectory.q0_rad = core::degToRad(235.0);
  c.trajectory.q_from_rad = c.trajectory.q0_rad;
  c.trajectory.qm_rad = core::degToRad(30.0);
  c.trajectory.omega_start_rad_s = kTwoPi * 0.25;
  c.trajectory.omega_end_rad_s = kTwoPi * 0.75;
  c.trajectory.duration_s = 10.0 * kTwoPi / c.trajectory.omega_start_rad_s;  // 10 repetitions
  c.pneumatic.balance_q0_rad = c.trajectory.q0_rad;
  c.pneumatic.pa_kpa = 150.0;
  c.pneumatic.pb_kpa = 150.0;
  switch (mode) {
    case core::ControlMode::kPatientInCharge:
      c.trajectory.kind = core::TrajectoryKind::kHold;
      break;
    case core::ControlMode::kRobotInCharge:
      c.trajectory.kind = core::TrajectoryKind::kHarmonic;
      c.stiffness_nm_per_rad = 300.0;
      c.damping_nms_per_rad = 10.0;
      break;
    case core::ControlMode::kAssistResist:
      c.trajectory.kind = core::TrajectoryKind::kHarmonic;
      c.trajectory.omega_start_rad_s = kTwoPi * 0.2;
      c.trajectory.duration_s = 10.0 * kTwoPi / c.trajectory.omega_start_rad_s;
      c.stiffness_nm_per_rad = 20.0;
      c.damping_nms_per_rad = 1.0;
      break;
  }
  // The motion starts and ends at rest instead of with a step of velocity qm w.
  core::fadeOverOnePeriod(c.trajectory);
  return c;
}

std::string modeRecordName(core::ControlMode mode) {
  switch (mode) {
    case core::ControlMode::kPatientInCharge:
      return "patient_in_charge";
    case core::ControlMode::kRobotInCharge:
      return "robot_in_charge";
    case core::ControlMode::kAssistResist:
      return "assist_resist";
  }
  return "?";
}

QString modeTitle(core::ControlMode mode) {
  switch (mode) {
    case core::ControlMode::kPatientInCharge:
      return QCoreApplication::translate("ModePanel", "Patient in charge");
    case core::ControlMode::kRobotInCharge:
      return QCoreApplication::translate("ModePanel", "Robot in charge");
    case core::ControlMode::kAssistResist:
      return QCoreApplication::translate("ModePanel", "Assist / Resist");
  }
  return {};
}

std::vector<NamedValue> flattenConfig(const core::ControllerConfig& c) {
  const auto& t = c.trajectory;
  const auto& p = c.pneumatic;
  return {
      {"controller.mode", text(modeRecordName(c.mode))},
      {"controller.stiffness_nm_per_rad", number(c.stiffness_nm_per_rad)},
      {"controller.damping_nms_per_rad", number(c.damping_nms_per_rad)},
      {"controller.trajectory.kind", text(trajectoryName(t.kind))},
      {"controller.trajectory.q0_rad", number(t.q0_rad)},
      {"controller.trajectory.qm_rad", number(t.qm_rad)},
      {"controller.trajectory.omega_start_rad_s", number(t.omega_start_rad_s)},
      {"controller.trajectory.omega_end_rad_s", number(t.omega_end_rad_s)},
      {"controller.trajectory.duration_s", number(t.duration_s)},
      {"controller.trajectory.q_from_rad", number(t.q_from_rad)},
      {"controller.trajectory.q_to_rad", number(t.q_to_rad)},
      {"controller.trajectory.fade_in_s", number(t.fade_in_s)},
      {"controller.trajectory.fade_out_s", number(t.fade_out_s)},
      {"controller.resist.viscous_nms_per_rad", number(c.resist.viscous_nms_per_rad)},
      {"controller.resist.constant_nm", number(c.resist.constant_nm)},
      {"controller.resist.velocity_band_rad_s", number(c.resist.velocity_band_rad_s)},
      {"controller.use_arm_load", c.use_arm_load ? "true" : "false"},
      {"controller.inertia_compensation", number(c.inertia_compensation)},
      {"controller.pneumatic.mode", text(pneumaticName(p.mode))},
      {"controller.pneumatic.lowpass_hz", number(p.lowpass_hz)},
      {"controller.pneumatic.cocontraction_kpa", number(p.cocontraction_kpa)},
      {"controller.pneumatic.rate_limit_kpa_s", number(p.rate_limit_kpa_s)},
      {"controller.pneumatic.balance_q0_rad", number(p.balance_q0_rad)},
      {"controller.pneumatic.pa_kpa", number(p.pa_kpa)},
      {"controller.pneumatic.pb_kpa", number(p.pb_kpa)},
      {"controller.blend_time_s", number(c.blend_time_s)},
      {"controller.approach_speed_rad_s", number(c.approach_speed_rad_s)},
  };
}

std::string configJson(const core::ControllerConfig& config) {
  QJsonObject o;
  for (const auto& v : flattenConfig(config)) {
    const QByteArray raw = QByteArray::fromStdString("[" + v.json + "]");
    const QJsonDocument d = QJsonDocument::fromJson(raw);
    o.insert(QString::fromStdString(v.name), d.array().at(0));
  }
  return QJsonDocument(o).toJson(QJsonDocument::Compact).toStdString();
}

std::vector<ConfigChange> diffConfigs(const core::ControllerConfig& before,
                                      const core::ControllerConfig& after) {
  const auto a = flattenConfig(before);
  const auto b = flattenConfig(after);
  std::vector<ConfigChange> out;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
    if (a[i].json != b[i].json) out.push_back({b[i].name, a[i].json, b[i].json});
  }
  return out;
}

}  // namespace hybridarm::ui
