#include "ui/controller_defaults.h"

#include <QCoreApplication>

#include <numbers>

#include "core/control/trajectory.h"
#include "core/model/units.h"

namespace hybridarm::ui {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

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

}  // namespace hybridarm::ui
