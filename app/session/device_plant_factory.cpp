#include "app/session/device_plant_factory.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <stdexcept>

#include "core/control/controller_config_json.h"
#include "core/control/pressure_allocation.h"
#include "core/model/units.h"
#include "core/session/arm_calibration.h"
#include "core/session/plant_truth.h"
#include "device/can/canopen/socketcan_plant.h"
#include "device/can/emulation/emulated_can_plant.h"
#include "device/can/transport/candump_recorder.h"
#include "device/sim/simulated_plant.h"

namespace hybridarm::app {
namespace {

using core::SessionRequest;
using core::SimulatedPatientKind;

double trajectoryStart(const core::TrajectorySpec& t) {
  return t.kind == core::TrajectoryKind::kHold || t.kind == core::TrajectoryKind::kMinimumJerk
             ? t.q_from_rad
             : t.q0_rad;
}

/// The angle a session starts at: the request's, else the controller's starting point (its hold
/// angle, or its trajectory's centre), else the patient's own motion's, else 235 deg.
double startAngle(const SessionRequest& r) {
  if (r.start.q_rad) return *r.start.q_rad;
  if (r.controller) return trajectoryStart(r.controller->trajectory);
  if (r.patient.motion) return trajectoryStart(*r.patient.motion);
  return core::degToRad(235.0);
}

bool movesOnItsOwn(core::SimulatedPatientKind kind) {
  return kind == SimulatedPatientKind::kActive || kind == SimulatedPatientKind::kCooperative ||
         kind == SimulatedPatientKind::kResisting;
}

nlohmann::json trajectoryJson(const core::TrajectorySpec& t) {
  return {{"kind", core::trajectoryRecordName(t.kind)},
          {"q0_rad", t.q0_rad},
          {"qm_rad", t.qm_rad},
          {"omega_start_rad_s", t.omega_start_rad_s},
          {"omega_end_rad_s", t.omega_end_rad_s},
          {"duration_s", t.duration_s},
          {"q_from_rad", t.q_from_rad},
          {"q_to_rad", t.q_to_rad},
          {"fade_in_s", t.fade_in_s},
          {"fade_out_s", t.fade_out_s}};
}

/// What the simulated patient resolved to: what acts, and only that.
nlohmann::json patientJson(const SessionRequest& r) {
  const core::SimulatedPatient& p = r.patient;
  nlohmann::json o{{"kind", core::simulatedPatientName(p.kind)},
                   {"carries_arm_weight", core::carriesArmWeight(p.kind)}};
  if (p.kind != SimulatedPatientKind::kNobody && p.spasm_torque_nm != 0.0) {
    o["spasm"] = {{"torque_nm", p.spasm_torque_nm},
                  {"start_s", p.spasm_start_s},
                  {"duration_s", p.spasm_duration_s}};
  }
  if (!movesOnItsOwn(p.kind)) return o;
  o["stiffness_nm_per_rad"] = p.stiffness_nm_per_rad;
  o["damping_nms_per_rad"] = p.damping_nms_per_rad;
  o["max_torque_nm"] = p.max_torque_nm;
  o["reaction_delay_s"] = p.reaction_delay_s;
  o["weakness"] = p.weakness;
  o["motion"] = trajectoryJson(simulatedPatientMotion(r));
  if (p.start_with_device) {
    o["motion_starts"] = {{"with_the_device", true}, {"lag_s", p.lag_s}};
  } else {
    o["motion_starts"] = {{"at_s", p.motion_start_s}};
  }
  return o;
}

/// Where the simulated joint starts: SimulationStart's values, else its rule (session_request.h).
struct ResolvedStart {
  double q_rad = 0.0;
  double pa_kpa = 0.0;
  double pb_kpa = 0.0;
};

ResolvedStart resolvedStart(const SessionRequest& r) {
  if (r.start.pa_kpa.has_value() != r.start.pb_kpa.has_value()) {
    throw std::invalid_argument("the simulation's start needs both bundle pressures, or neither");
  }
  ResolvedStart s;
  s.q_rad = startAngle(r);
  if (r.start.pa_kpa) {
    s.pa_kpa = *r.start.pa_kpa;
    s.pb_kpa = *r.start.pb_kpa;
    return s;
  }
  // Balanced for the controller's model (the patient's calibration, if any), not for the truth.
  const core::DeviceProfile model = core::controllerProfile(r);
  const core::JointProfile& joint = model.drivenJoint();
  const auto& g = joint.params.geometry;
  const bool arm = core::carriesArmWeight(r.patient.kind);
  const core::PressurePair p = core::balanceGravity(
      joint.params.pneumatics, g.pulley_radius_m, {g.bundle_q_min_rad, g.bundle_q_max_rad},
      arm ? joint.loads.exoskeleton_with_arm : joint.loads.exoskeleton, model.gravity_m_s2, s.q_rad,
      0.0);
  s.pa_kpa = p.pa_kpa;
  s.pb_kpa = p.pb_kpa;
  return s;
}

/// Sets up the simulation's patient, load, target and initial state.
void setUpSimulation(device::SimulatedPlant& plant, const SessionRequest& r) {
  const core::JointProfile& joint = r.profile.drivenJoint();
  const std::size_t j = plant.jointIndex(joint.params.name);
  const core::SimulatedPatient& p = r.patient;
  const bool arm = core::carriesArmWeight(p.kind);
  plant.setLoad(j,
                arm ? device::LoadChoice::kExoskeletonWithArm : device::LoadChoice::kExoskeleton);
  device::HumanParams human;
  human.mode = movesOnItsOwn(p.kind) ? device::HumanMode::kActivePatient
               : arm                 ? device::HumanMode::kPassiveArm
                                     : device::HumanMode::kAbsent;
  human.stiffness_nm_per_rad = p.stiffness_nm_per_rad;
  human.damping_nms_per_rad = p.damping_nms_per_rad;
  human.max_torque_nm = p.max_torque_nm;
  human.reaction_delay_s = p.reaction_delay_s;
  human.weakness = p.weakness;
  human.spasm_torque_nm = p.spasm_torque_nm;
  human.spasm_start_s = p.spasm_start_s;
  human.spasm_duration_s = p.spasm_duration_s;
  plant.setHuman(j, human);
  device::TargetMotion target;
  target.kind = device::TargetKind::kTrajectory;
  target.trajectory = simulatedPatientMotion(r);
  target.start_s = p.motion_start_s;
  target.start_with_device = p.start_with_device;
  target.lag_s = p.lag_s;
  plant.setTarget(j, target);
  const ResolvedStart start = resolvedStart(r);
  plant.setJointState(j, {start.q_rad, 0.0, start.pa_kpa, start.pb_kpa});
}

/// The CAN capture beside a CAN plant, and what it reports when it closes.
class CanLog {
 public:
  CanLog(const SessionRequest& r, device::can::CanPlant& master, const std::string& interface,
         bool simulation_clock) {
    if (r.can_log_path.empty()) return;
    path_ = r.can_log_path;
    device::can::CandumpRecorderOptions options;
    if (simulation_clock) {
      // On the simulation clock the bus runs ~200x real time: a ring of 2^18 frames (6 MB, ~2 s
      // of such traffic) lets the writer thread keep up with runs of some seconds; drops are
      // counted.
      options.ring_capacity = std::size_t{1} << 18;
      options.drain_period = std::chrono::milliseconds(5);
    }
    recorder_ = std::make_unique<device::can::CandumpRecorder>(path_, interface, options);
    master.setRecorder(recorder_.get());
  }

  [[nodiscard]] nlohmann::json path() const {
    return path_.empty() ? nlohmann::json() : nlohmann::json(path_);
  }
  [[nodiscard]] std::vector<std::string> startNotes() const {
    if (!recorder_) return {};
    return {"raw CAN traffic (candump log): " + std::filesystem::absolute(path_).string()};
  }
  core::PlantReport close() {
    core::PlantReport report;
    if (!recorder_) return report;
    recorder_->stop();
    report.lines.push_back("CAN log: " + std::to_string(recorder_->written()) +
                           " frames written to " + path_ + ", " +
                           std::to_string(recorder_->dropped()) + " dropped");
    if (!recorder_->writeError().empty()) {
      report.errors.push_back("the CAN log could not be written: " + recorder_->writeError());
    }
    return report;
  }

 private:
  std::string path_;
  std::unique_ptr<device::can::CandumpRecorder> recorder_;
};

/// The simulation, alone or behind the emulated CAN nodes.
class SimulatedSessionPlant final : public core::SessionPlant {
 public:
  explicit SimulatedSessionPlant(const SessionRequest& r) : request_(r) {
    auto plant = makeSimulation(r);
    start_ = resolvedStart(r);
    driven_ = plant->jointIndex(r.profile.drivenJoint().params.name);
    if (r.device == core::DeviceKind::kEmulatedCan) {
      // The master configures and starts the emulated nodes over the bus (CanStartupError on
      // failure); the emulated exoskeleton carries the simulation's driven joint as its one joint.
      emulated_ = std::make_unique<device::can::EmulatedCanPlant>(r.profile, std::move(plant));
      log_ = std::make_unique<CanLog>(r, emulated_->master(), "emulated",
                                      r.clock == core::ClockMode::kSimulated);
      emulated_->start();
      driven_ = 0;
    } else {
      sim_ = std::move(plant);
    }
  }

  core::Plant& plant() override {
    return emulated_ ? static_cast<core::Plant&>(*emulated_) : *sim_;
  }
  [[nodiscard]] std::size_t drivenJointIndex() const override { return driven_; }
  [[nodiscard]] std::vector<std::string> jointNames() const override {
    return {request_.profile.drivenJoint().params.name};
  }
  [[nodiscard]] nlohmann::json parameters() const override {
    const core::Plant& p = emulated_ ? static_cast<const core::Plant&>(*emulated_) : *sim_;
    return {
        {"kind", core::deviceKindName(request_.device)},
        {"name", p.name()},
        {"sensor_seed", request_.sensor_seed},
        {"simulated_patient", patientJson(request_)},
        {"plant_truth", core::plantTruthJson(request_.profile, request_.plant_truth)},
        {"start", {{"q_rad", start_.q_rad}, {"pa_kpa", start_.pa_kpa}, {"pb_kpa", start_.pb_kpa}}},
        {"can_log", log_ ? log_->path() : nlohmann::json()}};
  }
  [[nodiscard]] std::vector<std::string> startNotes() const override {
    return log_ ? log_->startNotes() : std::vector<std::string>{};
  }
  core::PlantReport close() override { return log_ ? log_->close() : core::PlantReport{}; }

 private:
  const SessionRequest& request_;
  ResolvedStart start_;
  std::size_t driven_ = 0;
  std::unique_ptr<device::SimulatedPlant> sim_;
  // The log outlives the master that feeds it: declared before the plant it records.
  std::unique_ptr<CanLog> log_;
  std::unique_ptr<device::can::EmulatedCanPlant> emulated_;
};

/// The real exoskeleton on the profile's CAN interface.
class CanSessionPlant final : public core::SessionPlant {
 public:
  explicit CanSessionPlant(const SessionRequest& r) : request_(r) {
    // Opens the interface, configures the nodes by SDO and starts them; throws with the cause.
    plant_ = device::can::SocketCanPlant::open(r.profile, r.profile.control_period_s);
    log_ = std::make_unique<CanLog>(r, plant_->master(), std::string(plant_->name()), false);
  }

  core::Plant& plant() override { return *plant_; }
  [[nodiscard]] std::size_t drivenJointIndex() const override { return 0; }
  [[nodiscard]] std::vector<std::string> jointNames() const override {
    return {request_.profile.drivenJoint().params.name};
  }
  [[nodiscard]] nlohmann::json parameters() const override {
    return {{"kind", "can"},
            {"name", plant_->name()},
            {"interface", request_.profile.can ? request_.profile.can->interface_name : ""},
            {"bitrate_bit_s", request_.profile.can ? request_.profile.can->bitrate_bit_s : 0},
            {"can_log", log_->path()}};
  }
  [[nodiscard]] std::vector<std::string> startNotes() const override { return log_->startNotes(); }
  core::PlantReport close() override { return log_->close(); }

 private:
  const SessionRequest& request_;
  // The log outlives the master that feeds it: declared before the plant it records.
  std::unique_ptr<CanLog> log_;
  std::unique_ptr<device::can::SocketCanPlant> plant_;
};

}  // namespace

core::TrajectorySpec simulatedPatientMotion(const SessionRequest& r) {
  if (r.patient.kind == SimulatedPatientKind::kResisting) {
    core::TrajectorySpec hold;  // holds the arm where the session starts
    hold.kind = core::TrajectoryKind::kHold;
    hold.q_from_rad = startAngle(r);
    return hold;
  }
  if (r.patient.motion) return *r.patient.motion;
  if (r.controller) {
    const core::TrajectorySpec& t = r.controller->trajectory;
    if (t.kind == core::TrajectoryKind::kHarmonic || t.kind == core::TrajectoryKind::kSweep)
      return t;
  }
  core::TrajectorySpec t;
  t.kind = core::TrajectoryKind::kHarmonic;
  t.q0_rad = startAngle(r);
  t.qm_rad = core::degToRad(25.0);
  t.omega_start_rad_s = 2.0 * std::numbers::pi * 0.25;
  t.duration_s = 3600.0;
  t.q_from_rad = t.q0_rad;
  core::fadeOverOnePeriod(t);
  return t;
}

std::unique_ptr<device::SimulatedPlant> makeSimulation(const SessionRequest& r) {
  device::SimConfig sim;
  sim.joint_names = {r.profile.drivenJoint().params.name};
  sim.sensors.seed = r.sensor_seed;
  // The profile's period, integrated at the default's RK4 sub-step (0.5 ms) or finer: the stiffest
  // parts of the model (the end stops) are stable only up to it (docs/simulation.md).
  const double substep_s =
      device::IntegratorParams{}.period_s / device::IntegratorParams{}.substeps;
  sim.integrator.period_s = r.profile.control_period_s;
  sim.integrator.substeps =
      std::max(1, static_cast<int>(std::ceil(r.profile.control_period_s / substep_s - 1e-9)));
  // The plant integrates its own truth (the patient's arm, the joint's friction, #20); the
  // controller, the supervisor and the emulated nodes keep the profile they were given.
  auto plant = std::make_unique<device::SimulatedPlant>(
      core::plantTruthProfile(r.profile, r.plant_truth), sim);
  setUpSimulation(*plant, r);
  return plant;
}

std::unique_ptr<core::SessionPlant> DevicePlantFactory::open(const SessionRequest& request) {
  if (request.device == core::DeviceKind::kCan) return std::make_unique<CanSessionPlant>(request);
  return std::make_unique<SimulatedSessionPlant>(request);
}

}  // namespace hybridarm::app
