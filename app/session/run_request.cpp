#include "app/session/run_request.h"

#include <array>

#include "core/model/units.h"

namespace hybridarm::app {
namespace {

template <typename E>
struct Named {
  E value;
  std::string_view name;
};

constexpr std::array<Named<RunMode>, 4> kModes{{{RunMode::kPassive, "passive"},
                                                {RunMode::kPatient, "patient"},
                                                {RunMode::kRobot, "robot"},
                                                {RunMode::kAssist, "assist"}}};
// The scenarios by core's names, and the CLI's older spellings of two of them.
constexpr std::array<Named<PatientKind>, 7> kPatients{{{PatientKind::kNobody, "none"},
                                                       {PatientKind::kRelaxedArm, "relaxed"},
                                                       {PatientKind::kRelaxedArm, "passive"},
                                                       {PatientKind::kActive, "active"},
                                                       {PatientKind::kCooperative, "cooperative"},
                                                       {PatientKind::kResisting, "resisting"},
                                                       {PatientKind::kSpasm, "spasm"}}};
constexpr std::array<Named<PneumaticsKind>, 4> kPneumatics{
    {{PneumaticsKind::kLowFrequency, "lowfreq"},
     {PneumaticsKind::kBalance, "balance"},
     {PneumaticsKind::kFixed, "fixed"},
     {PneumaticsKind::kOff, "off"}}};

template <typename E, std::size_t N>
std::optional<E> lookup(const std::array<Named<E>, N>& table, std::string_view name) {
  for (const auto& entry : table) {
    if (entry.name == name) return entry.value;
  }
  return std::nullopt;
}

PatientKind patientOf(const RunRequest& r) {
  return r.patient.value_or(r.mode == RunMode::kRobot ? PatientKind::kRelaxedArm
                                                      : PatientKind::kActive);
}

core::TrajectorySpec sweepOf(const RunRequest& r) {
  core::TrajectorySpec t;
  t.kind = core::TrajectoryKind::kSweep;
  t.q0_rad = r.q0_rad.value_or(core::degToRad(235.0));
  t.qm_rad = r.qm_rad.value_or(core::degToRad(r.mode == RunMode::kRobot ? 40.0 : 55.0));
  t.omega_start_rad_s = 1.0;
  t.omega_end_rad_s = r.omega_max_rad_s.value_or(6.0);
  t.duration_s = r.sweep_duration_s;
  t.fade_in_s = r.sweep_fade_in_s;
  t.fade_out_s = r.sweep_fade_out_s;
  t.q_from_rad = t.q0_rad;
  return t;
}

}  // namespace

std::optional<RunMode> parseRunMode(std::string_view name) { return lookup(kModes, name); }
std::optional<PatientKind> parsePatientKind(std::string_view name) {
  return lookup(kPatients, name);
}
std::optional<PneumaticsKind> parsePneumaticsKind(std::string_view name) {
  return lookup(kPneumatics, name);
}
std::string_view runModeName(RunMode mode) {
  for (const auto& entry : kModes) {
    if (entry.value == mode) return entry.name;
  }
  return "?";
}

core::ControllerConfig controllerConfigFor(const RunRequest& r) {
  core::ControllerConfig c;
  c.trajectory = sweepOf(r);
  c.use_arm_load = core::carriesArmWeight(patientOf(r));
  c.arm_support = r.arm_support.value_or(0.0);
  c.observe_friction = r.observe_friction.value_or(false);
  switch (r.mode) {
    case RunMode::kPatient:
    case RunMode::kPassive:
      c.mode = core::ControlMode::kPatientInCharge;
      c.stiffness_nm_per_rad = r.stiffness_nm_per_rad.value_or(0.0);
      c.damping_nms_per_rad = r.damping_nms_per_rad.value_or(0.0);
      c.trajectory.kind = core::TrajectoryKind::kHold;
      break;
    case RunMode::kRobot:
      c.mode = core::ControlMode::kRobotInCharge;
      c.stiffness_nm_per_rad = r.stiffness_nm_per_rad.value_or(300.0);
      c.damping_nms_per_rad = r.damping_nms_per_rad.value_or(10.0);
      break;
    case RunMode::kAssist:
      c.mode = core::ControlMode::kAssistResist;
      c.stiffness_nm_per_rad = r.stiffness_nm_per_rad.value_or(20.0);
      c.damping_nms_per_rad = r.damping_nms_per_rad.value_or(1.0);
      break;
  }
  const auto pneumatics = r.pneumatics.value_or(PneumaticsKind::kLowFrequency);
  c.pneumatic.cocontraction_kpa = r.cocontraction_kpa.value_or(c.pneumatic.cocontraction_kpa);
  switch (pneumatics) {
    case PneumaticsKind::kLowFrequency:
      c.pneumatic.mode = core::PneumaticMode::kLowFrequency;
      break;
    case PneumaticsKind::kBalance:
      c.pneumatic.mode = core::PneumaticMode::kGravityBalance;
      c.pneumatic.balance_q0_rad = c.trajectory.q0_rad;
      break;
    case PneumaticsKind::kFixed:
      c.pneumatic.mode = core::PneumaticMode::kFixed;
      c.pneumatic.pa_kpa = r.pa_kpa.value_or(0.0);
      c.pneumatic.pb_kpa = r.pb_kpa.value_or(0.0);
      break;
    case PneumaticsKind::kOff:
      c.pneumatic.mode = core::PneumaticMode::kFixed;
      c.pneumatic.pa_kpa = 0.0;
      c.pneumatic.pb_kpa = 0.0;
      break;
  }
  return c;
}

core::SessionRequest sessionRequestFor(const RunRequest& r, const core::DeviceProfile& profile,
                                       std::string profile_text, std::string profile_source) {
  core::SessionRequest s;
  s.device = r.plant;
  s.profile = profile;
  s.profile_text = std::move(profile_text);
  s.profile_source = std::move(profile_source);
  if (r.mode != RunMode::kPassive) s.controller = controllerConfigFor(r);
  const core::TrajectorySpec sweep = sweepOf(r);
  s.patient = core::simulatedPatientScenario(patientOf(r));
  if (s.patient.kind == PatientKind::kActive) {
    // The paper's patient performs the sweep with the simulation's default muscles (300 N m/rad):
    // one who insists on their own timing (docs/simulation.md).
    s.patient.motion = sweep;
    s.patient.motion_start_s = r.sweep_start_s;
  }
  s.plant_truth = r.plant_truth;
  s.patient.lag_s = r.patient_lag_s.value_or(s.patient.lag_s);
  s.patient.weakness = r.patient_weakness.value_or(s.patient.weakness);
  if (r.spasm_start_s || r.spasm_torque_nm || r.spasm_duration_s) {
    const core::SimulatedPatient spasm = core::simulatedPatientScenario(PatientKind::kSpasm);
    s.patient.spasm_start_s = r.spasm_start_s.value_or(spasm.spasm_start_s);
    s.patient.spasm_torque_nm = r.spasm_torque_nm.value_or(spasm.spasm_torque_nm);
    s.patient.spasm_duration_s = r.spasm_duration_s.value_or(spasm.spasm_duration_s);
  }
  s.start.q_rad = sweep.q0_rad;
  if (r.mode == RunMode::kPassive) {
    // The passive drives of the paper's (14): pa = 10 kPa, pb = 0.
    s.start.pa_kpa = 10.0;
    s.start.pb_kpa = 0.0;
  }
  s.sensor_seed = r.seed;
  s.safety.velocity_limit_rad_s = r.velocity_limit_rad_s;
  s.safety.interaction_yield_nm = r.interaction_yield_nm;
  s.clock = r.realtime ? core::ClockMode::kRealtime : core::ClockMode::kSimulated;
  s.duration_s = r.duration_s;
  s.drive_at_start = r.start_on_session_start;
  s.can_log_path = r.can_log_path;
  s.use_patient_calibration = r.use_patient_calibration;
  return s;
}

}  // namespace hybridarm::app
