#include "app/gui/plant_connector.h"

#include <algorithm>
#include <numbers>
#include <stdexcept>

#include "core/control/pressure_allocation.h"
#include "core/control/therapy_handler.h"
#include "core/control/trajectory.h"
#include "core/model/units.h"
#include "core/safety/safety_limits.h"
#include "device/can/canopen/socketcan_plant.h"
#include "device/can/emulation/emulated_can_plant.h"
#include "device/sim/simulated_plant.h"

namespace hybridarm::app {
namespace {

std::string_view patientName(ui::SimulatedPatient p) {
  switch (p) {
    case ui::SimulatedPatient::kActive:
      return "active";
    case ui::SimulatedPatient::kRelaxedArm:
      return "relaxed_arm";
    case ui::SimulatedPatient::kNobody:
      return "nobody";
  }
  return "?";
}

/// What the simulated active patient does: the session's motion if it has one, else a gentle
/// harmonic around q0 (+-25 deg at 0.25 Hz) for an hour.
core::TrajectorySpec patientMotion(const core::ControllerConfig& c) {
  core::TrajectorySpec t = c.trajectory;
  if (t.kind == core::TrajectoryKind::kHarmonic || t.kind == core::TrajectoryKind::kSweep) return t;
  t.kind = core::TrajectoryKind::kHarmonic;
  t.q0_rad = c.trajectory.q_from_rad;
  t.qm_rad = core::degToRad(25.0);
  t.omega_start_rad_s = 2.0 * std::numbers::pi * 0.25;
  t.duration_s = 3600.0;
  t.q_from_rad = t.q0_rad;
  core::fadeOverOnePeriod(t);
  return t;
}

/// The profile's default limits, with a wider cycle-timing watchdog. The simulated joint advances
/// exactly one period per exchange whatever the wall clock does, so a late cycle cannot hurt it;
/// on a desktop or a shared virtual machine the default (3 late cycles in a row, or a 10 ms gap)
/// would stop demonstrations every few seconds. The watchdog stays armed: 25 late cycles in a row
/// or a 250 ms stall still fault. A real device (issue #7) keeps the defaults.
core::SafetyLimits simulationLimits(const core::JointProfile& joint) {
  core::SafetyLimits l = core::defaultSafetyLimits(joint);
  l.watchdog.max_overrun_cycles = std::max<std::uint32_t>(l.watchdog.max_overrun_cycles, 25);
  l.watchdog.max_skipped_deadlines = std::max<std::uint32_t>(l.watchdog.max_skipped_deadlines, 250);
  core::validateForJoint(l, joint);
  return l;
}

class SimLink final : public ui::DeviceLink {
 public:
  SimLink(const core::DeviceProfile& profile, const ui::DeviceRequest& request, bool realtime)
      : patient_(request.patient), seed_(request.seed), device_(request.device) {
    const core::JointProfile* joint = profile.findJoint("J2");
    if (joint == nullptr)
      throw std::invalid_argument("the profile has no joint named J2, which the simulation drives");
    device::SimConfig sim;
    sim.sensors.seed = request.seed;
    plant_ = std::make_unique<device::SimulatedPlant>(profile, sim);
    const std::size_t j = plant_->jointIndex("J2");
    const bool arm = request.patient == ui::SimulatedPatient::kRelaxedArm;
    plant_->setLoad(
        j, arm ? device::LoadChoice::kExoskeletonWithArm : device::LoadChoice::kExoskeleton);
    device::HumanParams human;
    human.mode = request.patient == ui::SimulatedPatient::kActive
                     ? device::HumanMode::kActivePatient
                 : arm ? device::HumanMode::kPassiveArm
                       : device::HumanMode::kAbsent;
    // A cooperative patient: a soft PD toward the motion (the sim's default 300 N m/rad is a
    // patient who insists on their own timing, and a robot-in-charge session becomes a tug of war).
    human.stiffness_nm_per_rad = 40.0;
    human.damping_nms_per_rad = 2.0;
    human.max_torque_nm = 15.0;
    plant_->setHuman(j, human);
    device::TargetMotion target;
    target.kind = device::TargetKind::kTrajectory;
    target.trajectory = patientMotion(request.config);
    target.start_s = 1.0;
    plant_->setTarget(j, target);
    const auto& g = joint->params.geometry;
    const core::LoadParams& load =
        arm ? joint->loads.exoskeleton_with_arm : joint->loads.exoskeleton;
    const double q0 = request.config.trajectory.kind == core::TrajectoryKind::kHold
                          ? request.config.trajectory.q_from_rad
                          : request.config.trajectory.q0_rad;
    const core::PressurePair initial = core::balanceGravity(
        joint->params.pneumatics, g.pulley_radius_m, {g.bundle_q_min_rad, g.bundle_q_max_rad}, load,
        profile.gravity_m_s2, q0, 0.0);
    plant_->setJointState(j, {q0, 0.0, initial.pa_kpa, initial.pb_kpa});

    core::Plant* loop_plant = plant_.get();
    if (device_ == ui::DeviceKind::kEmulatedCan) {
      // The same simulation behind the emulated nodes: the master configures and starts them
      // over the bus here (CanStartupError on failure), and every cycle crosses the socketpair.
      emulated_ = device::can::makeEmulatedCanPlant(profile, std::move(plant_));
      loop_plant = emulated_.get();
    }
    core::TherapyHandlerOptions options;
    options.joint_index = j;
    handler_ = std::make_unique<core::TherapyHandler>(
        profile, request.config, simulationLimits(*joint), loop_plant->periodSeconds(), options);
    core::ControlLoopOptions loop;
    loop.rate_hz = 1.0 / loop_plant->periodSeconds();
    loop.clock = realtime ? core::ClockMode::kRealtime : core::ClockMode::kSimulated;
    facade_ = std::make_unique<core::ControlFacade>(*loop_plant, *handler_, loop);
    name_ = std::string(loop_plant->name());
  }

  core::ControlFacade& facade() override { return *facade_; }
  [[nodiscard]] std::string kind() const override { return ui::deviceKindName(device_); }
  [[nodiscard]] std::string name() const override { return name_; }
  [[nodiscard]] std::vector<std::string> jointNames() const override { return {"J2"}; }
  [[nodiscard]] std::string parametersJson() const override {
    return std::string("{\"kind\":\"") + ui::deviceKindName(device_) + "\",\"simulated_patient\":\"" +
           std::string(patientName(patient_)) + "\",\"sensor_seed\":" + std::to_string(seed_) + "}";
  }

 private:
  ui::SimulatedPatient patient_;
  std::uint64_t seed_;
  ui::DeviceKind device_;
  std::string name_;
  // Declared in construction order; destroyed in reverse: the facade stops the loop first.
  std::unique_ptr<device::SimulatedPlant> plant_;            // kSimulated
  std::unique_ptr<device::can::EmulatedCanPlant> emulated_;  // kEmulatedCan: owns the simulation
  std::unique_ptr<core::TherapyHandler> handler_;
  std::unique_ptr<core::ControlFacade> facade_;
};

/// The real exoskeleton on the profile's CAN interface, with every default safety limit.
class CanLink final : public ui::DeviceLink {
 public:
  CanLink(const core::DeviceProfile& profile, const ui::DeviceRequest& request, bool realtime) {
    const core::JointProfile* joint = profile.findJoint("J2");
    if (joint == nullptr)
      throw std::invalid_argument("the profile has no joint named J2, which the CAN plant drives");
    // Opens the interface, configures the nodes by SDO and starts them; throws with the cause.
    plant_ = device::can::SocketCanPlant::open(profile, device::SimConfig{}.integrator.period_s);
    core::TherapyHandlerOptions options;
    options.joint_index = 0;
    handler_ = std::make_unique<core::TherapyHandler>(
        profile, request.config, core::defaultSafetyLimits(*joint), plant_->periodSeconds(), options);
    core::ControlLoopOptions loop;
    loop.rate_hz = 1.0 / plant_->periodSeconds();
    loop.clock = realtime ? core::ClockMode::kRealtime : core::ClockMode::kSimulated;
    facade_ = std::make_unique<core::ControlFacade>(*plant_, *handler_, loop);
  }

  core::ControlFacade& facade() override { return *facade_; }
  [[nodiscard]] std::string kind() const override { return "can"; }
  [[nodiscard]] std::string name() const override { return std::string(plant_->name()); }
  [[nodiscard]] std::vector<std::string> jointNames() const override { return {"J2"}; }
  [[nodiscard]] std::string parametersJson() const override {
    return "{\"kind\":\"can\",\"interface\":\"" + std::string(plant_->name()) + "\"}";
  }

 private:
  std::unique_ptr<device::can::SocketCanPlant> plant_;
  std::unique_ptr<core::TherapyHandler> handler_;
  std::unique_ptr<core::ControlFacade> facade_;
};

}  // namespace

std::unique_ptr<ui::DeviceLink> PlantConnector::connect(const core::DeviceProfile& profile,
                                                        const ui::DeviceRequest& request) {
  if (request.device == ui::DeviceKind::kCan) return std::make_unique<CanLink>(profile, request, realtime_);
  return std::make_unique<SimLink>(profile, request, realtime_);
}

}  // namespace hybridarm::app
