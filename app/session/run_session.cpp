#include "app/session/run_session.h"

#include <array>
#include <chrono>
#include <stdexcept>

#include "core/model/units.h"
#include "core/safety/safety_limits.h"
#include "device/can/canopen/socketcan_plant.h"
#include "device/can/emulation/emulated_can_plant.h"

namespace hybridarm::app {
namespace {

template <typename E>
struct Named {
  E value;
  std::string_view name;
};

constexpr std::array<Named<RunMode>, 4> kModes{
    {{RunMode::kPassive, "passive"}, {RunMode::kPatient, "patient"}, {RunMode::kRobot, "robot"}, {RunMode::kAssist, "assist"}}};
constexpr std::array<Named<PatientKind>, 3> kPatients{
    {{PatientKind::kNone, "none"}, {PatientKind::kPassiveArm, "passive"}, {PatientKind::kActive, "active"}}};
constexpr std::array<Named<PneumaticsKind>, 4> kPneumatics{{{PneumaticsKind::kLowFrequency, "lowfreq"},
                                                            {PneumaticsKind::kBalance, "balance"},
                                                            {PneumaticsKind::kFixed, "fixed"},
                                                            {PneumaticsKind::kOff, "off"}}};
constexpr std::array<Named<PlantKind>, 3> kPlants{
    {{PlantKind::kSim, "sim"}, {PlantKind::kCanEmulated, "can-emulated"}, {PlantKind::kCan, "can"}}};

template <typename E, std::size_t N>
std::optional<E> lookup(const std::array<Named<E>, N>& table, std::string_view name) {
  for (const auto& entry : table) {
    if (entry.name == name) return entry.value;
  }
  return std::nullopt;
}

PatientKind patientOf(const RunRequest& r) {
  return r.patient.value_or(r.mode == RunMode::kRobot ? PatientKind::kPassiveArm : PatientKind::kActive);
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
std::optional<PatientKind> parsePatientKind(std::string_view name) { return lookup(kPatients, name); }
std::optional<PneumaticsKind> parsePneumaticsKind(std::string_view name) { return lookup(kPneumatics, name); }
std::optional<PlantKind> parsePlantKind(std::string_view name) { return lookup(kPlants, name); }
std::string_view plantKindName(PlantKind kind) {
  for (const auto& entry : kPlants) {
    if (entry.value == kind) return entry.name;
  }
  return "?";
}
std::string_view runModeName(RunMode mode) {
  for (const auto& entry : kModes) {
    if (entry.value == mode) return entry.name;
  }
  return "?";
}

core::CycleHandler& RunSession::handler() const {
  if (therapy) return *therapy;
  return *passive;
}

core::ControllerConfig controllerConfigFor(const RunRequest& r) {
  core::ControllerConfig c;
  c.trajectory = sweepOf(r);
  c.use_arm_load = patientOf(r) == PatientKind::kPassiveArm;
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
    case PneumaticsKind::kLowFrequency: c.pneumatic.mode = core::PneumaticMode::kLowFrequency; break;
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

/// The simulated plant's patient, load, target motion and initial state for the request.
void setUpSimulation(RunSession& s, const core::DeviceProfile& profile, const core::JointProfile& jp,
                     const RunRequest& r) {
  const core::JointProfile* joint = &jp;
  const std::size_t j = s.plant->jointIndex("J2");
  const core::TrajectorySpec sweep = sweepOf(r);
  const PatientKind patient = patientOf(r);
  s.plant->setLoad(j, patient == PatientKind::kPassiveArm ? device::LoadChoice::kExoskeletonWithArm
                                                          : device::LoadChoice::kExoskeleton);
  device::HumanParams human;
  human.mode = patient == PatientKind::kActive     ? device::HumanMode::kActivePatient
               : patient == PatientKind::kPassiveArm ? device::HumanMode::kPassiveArm
                                                      : device::HumanMode::kAbsent;
  s.plant->setHuman(j, human);
  device::TargetMotion target;
  target.kind = device::TargetKind::kTrajectory;
  target.trajectory = sweep;
  target.start_s = r.sweep_start_s;
  s.plant->setTarget(j, target);
  // The session starts where a therapist leaves the exoskeleton before pressing Start: at q0 with
  // the bundles at the pressures that balance the load there (valves closed hold them), or, for
  // the passive drives of the paper's (14), at its pa = 10 kPa, pb = 0.
  const auto& g = joint->params.geometry;
  const core::LoadParams& load =
      patient == PatientKind::kPassiveArm ? joint->loads.exoskeleton_with_arm : joint->loads.exoskeleton;
  core::PressurePair initial{10.0, 0.0, 0.0, false};
  if (r.mode != RunMode::kPassive) {
    initial = core::balanceGravity(joint->params.pneumatics, g.pulley_radius_m, {g.bundle_q_min_rad, g.bundle_q_max_rad},
                                   load, profile.gravity_m_s2, sweep.q0_rad, 0.0);
  }
  s.plant->setJointState(j, {sweep.q0_rad, 0.0, initial.pa_kpa, initial.pb_kpa});
}

RunSession makeRunSession(const core::DeviceProfile& profile, const RunRequest& r) {
  const core::JointProfile* joint = profile.findJoint("J2");
  if (joint == nullptr) throw std::invalid_argument("the profile has no joint named J2, which the simulation drives");
  RunSession s;
  s.joint = *joint;
  const auto& dt = joint->params.drive_train;
  s.motor_limit_nm = std::min(dt.motor_peak_torque_nm, dt.gearheadLimitedMotorTorqueNm());

  // The request is checked before any plant is made: a bad one never starts a bus.
  std::optional<core::ControllerConfig> config;
  core::SafetyLimits limits = core::defaultSafetyLimits(*joint);
  if (r.mode != RunMode::kPassive) {
    config = controllerConfigFor(r);
    if (auto why = core::checkControllerConfig(*config, *joint)) throw std::invalid_argument(*why);
    if (r.velocity_limit_rad_s) {
      limits.velocity.limit_rad_s = *r.velocity_limit_rad_s;
      limits.velocity.fault_rad_s = 1.5 * *r.velocity_limit_rad_s;
      limits.velocity.brake_damping_nms_per_rad =
          limits.torque.joint_torque_nm / (limits.velocity.fault_rad_s - limits.velocity.limit_rad_s);
      core::validate(limits);
    }
    const core::TrajectorySpec sweep = sweepOf(r);
    const double peak_velocity = sweep.qm_rad * sweep.omega_end_rad_s;
    if (r.mode != RunMode::kPatient && peak_velocity > limits.velocity.limit_rad_s) {
      throw std::invalid_argument("the sweep's peak velocity qm * omega_max = " + std::to_string(peak_velocity) +
                                  " rad/s exceeds the supervisor's joint-velocity limit " +
                                  std::to_string(limits.velocity.limit_rad_s) +
                                  " rad/s; lower --qm or --omega-max, or raise --velocity-limit");
    }
  }

  s.limits = limits;

  device::SimConfig sim;
  sim.sensors.seed = r.seed;
  if (r.plant == PlantKind::kCan) {
    // The real exoskeleton: no simulation, no simulated patient; its one joint is index 0.
    auto plant = device::can::SocketCanPlant::open(profile, sim.integrator.period_s);
    if (!r.can_log_path.empty()) {
      s.can_log = std::make_unique<device::can::CandumpRecorder>(r.can_log_path, std::string(plant->name()));
      plant->master().setRecorder(s.can_log.get());
    }
    s.bus_plant = std::move(plant);
  } else {
    s.plant = std::make_unique<device::SimulatedPlant>(profile, sim);
    setUpSimulation(s, profile, *joint, r);
  }
  const std::size_t j = s.plant ? s.plant->jointIndex("J2") : 0;
  if (r.plant == PlantKind::kCanEmulated) {
    // Configures and starts the emulated nodes over the bus (CanStartupError on failure). The
    // emulated exoskeleton carries the simulation's J2 as its one joint.
    auto plant = std::make_unique<device::can::EmulatedCanPlant>(profile, std::move(s.plant));
    if (!r.can_log_path.empty()) {
      // On the simulation clock the bus runs ~200x real time: a ring of 2^18 frames (6 MB, ~2 s of
      // such traffic) lets the writer thread keep up with runs of some seconds; drops are counted.
      device::can::CandumpRecorderOptions options;
      options.ring_capacity = std::size_t{1} << 18;
      options.drain_period = std::chrono::milliseconds(5);
      s.can_log = std::make_unique<device::can::CandumpRecorder>(r.can_log_path, "emulated", options);
      plant->master().setRecorder(s.can_log.get());
    }
    plant->start();
    s.bus_plant = std::move(plant);
  }

  if (r.mode == RunMode::kPassive) {
    s.passive = std::make_unique<core::PassiveHandler>();
    return s;
  }
  core::TherapyHandlerOptions options;
  options.joint_index = s.bus_plant ? 0 : j;
  options.start_on_session_start = r.start_on_session_start;
  s.therapy = std::make_unique<core::TherapyHandler>(profile, *config, limits, s.loopPlant().periodSeconds(), options);
  return s;
}

void drainEvents(RunSession& session, SessionEvents& out,
                 const std::function<void(const core::SupervisorEvent&)>& each) {
  if (!session.therapy) {
    out.final_state = "passive";
    return;
  }
  core::SupervisorEvent e;
  while (session.therapy->events().pop(e)) {
    ++out.events;
    if (each) each(e);
    if (e.kind != core::SupervisorEventKind::kFaultLatched) continue;
    if (++out.faults == 1) {
      out.first_fault = std::string(core::technicalName(e.fault)) + ": " + std::string(core::clinicianMessage(e.fault));
    }
  }
  out.final_state = std::string(core::stateName(session.therapy->supervisor().state()));
}

}  // namespace hybridarm::app
