#include "device/sim/simulated_plant.h"

#include <array>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

namespace hybridarm::device {
namespace {

constexpr double kPaPerKpa = 1000.0;
// Largest h |lambda| accepted for any rate of the model. Classical RK4 is stable on the negative
// real axis up to 2.785 and on the imaginary axis up to 2.828; 1.0 keeps a margin for the rates
// the estimates do not bound tightly and keeps the local error small (docs/simulation.md).
constexpr double kMaxStepTimesRate = 1.0;

SimConfig validated(SimConfig config) {
  validateSimConfig(config);
  return config;
}

JointState axpy(const JointState& s, double h, const JointDerivative& d) {
  return {s.q_rad + h * d.q_rate, s.qd_rad_s + h * d.qd_rate, s.pa_abs_pa + h * d.pa_rate,
          s.pb_abs_pa + h * d.pb_rate};
}

constexpr core::JointCommand kSafeCommand{};

void requireFinite(const char* field, double v) {
  if (!std::isfinite(v)) throw std::invalid_argument(std::string(field) + " must be finite");
}

}  // namespace

SimulatedPlant::SimulatedPlant(const core::DeviceProfile& profile, SimConfig config)
    : config_(validated(std::move(config))),
      period_ns_(std::llround(config_.integrator.period_s * 1.0e9)),
      substep_s_(config_.integrator.period_s / config_.integrator.substeps),
      stage_targets_(2 * static_cast<std::size_t>(config_.integrator.substeps) + 1),
      stage_spasm_nm_(stage_targets_.size(), 0.0),
      sensors_(config_.sensors) {
  joints_.reserve(config_.joint_names.size());
  for (const auto& joint_name : config_.joint_names) {
    const core::JointProfile* jp = profile.findJoint(joint_name);
    if (jp == nullptr) {
      throw std::invalid_argument("SimConfig.joint_names: \"" + joint_name +
                                  "\" is not a joint of profile \"" + profile.name + "\"");
    }
    Joint j{JointDynamics(*jp, config_, profile.gravity_m_s2),
            MotorDriveSim(jp->params.drive_train, config_.drive.torque_bandwidth_hz,
                          config_.integrator.period_s, stage_targets_.size()),
            {},
            {}};
    checkStability(j);
    joints_.push_back(std::move(j));
  }
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    const auto& g = joints_[i].dynamics.profile().params.geometry;
    setJointState(i, {0.5 * (g.range_min_rad + g.range_max_rad), 0.0, 0.0, 0.0});
  }
}

void SimulatedPlant::checkStability(const Joint& joint) const {
  const StiffnessEstimate k = joint.dynamics.stiffness(joint.drive.limitNm());
  struct NamedRate {
    const char* field;
    double rate;
  };
  const std::array<NamedRate, 7> rates{{
      {"SimConfig.end_stop.stiffness_nm_per_rad", k.end_stop_omega},
      {"SimConfig.end_stop.damping_nms_per_rad", k.end_stop_damping},
      {"SimConfig.friction.coulomb_velocity_band_rad_s", k.coulomb_band},
      {"SimConfig.friction.efficiency_velocity_band_rad_s", k.efficiency_band},
      {"SimConfig.pneumatics.laminar_pressure_ratio", k.valve_laminar},
      {"SimConfig.pneumatics.regulator.proportional_band_kpa", k.regulator_loop},
      {"HumanParams.damping_nms_per_rad", k.human_damping},
  }};
  for (const auto& r : rates) {
    if (substep_s_ * r.rate <= kMaxStepTimesRate) continue;
    std::ostringstream s;
    s << r.field << " makes the model too stiff for the sub-step of " << substep_s_
      << " s on joint " << joint.dynamics.profile().params.name
      << ": h * rate = " << substep_s_ * r.rate << ", allowed <= " << kMaxStepTimesRate
      << " (raise integrator.substeps or soften the parameter)";
    throw std::invalid_argument(s.str());
  }
}

SimulatedPlant::Joint& SimulatedPlant::at(std::size_t joint) {
  if (joint >= joints_.size())
    throw std::out_of_range("SimulatedPlant: joint index " + std::to_string(joint));
  return joints_[joint];
}

const SimulatedPlant::Joint& SimulatedPlant::at(std::size_t joint) const {
  if (joint >= joints_.size())
    throw std::out_of_range("SimulatedPlant: joint index " + std::to_string(joint));
  return joints_[joint];
}

std::size_t SimulatedPlant::jointIndex(std::string_view joint_name) const {
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    if (joints_[i].dynamics.profile().params.name == joint_name) return i;
  }
  throw std::out_of_range("SimulatedPlant: no simulated joint \"" + std::string(joint_name) + "\"");
}

void SimulatedPlant::setLoad(std::size_t joint, LoadChoice load) {
  at(joint).dynamics.setLoad(load);
  refresh();
}

void SimulatedPlant::setHuman(std::size_t joint, const HumanParams& params) {
  Joint& j = at(joint);
  const HumanParams previous = j.dynamics.human().params();
  j.dynamics.human().configure(params, config_.integrator.period_s);
  try {
    checkStability(j);
  } catch (...) {
    j.dynamics.human().configure(previous, config_.integrator.period_s);
    throw;
  }
  j.dynamics.human().reset(j.state.q_rad, j.state.qd_rad_s);
  refresh();
}

void SimulatedPlant::setTarget(std::size_t joint, const TargetMotion& target) {
  at(joint).dynamics.human().setTarget(target);
  refresh();
}

void SimulatedPlant::setJointState(std::size_t joint, const JointInitialState& st) {
  Joint& j = at(joint);
  requireFinite("JointInitialState.q_rad", st.q_rad);
  requireFinite("JointInitialState.qd_rad_s", st.qd_rad_s);
  requireFinite("JointInitialState.pa_kpa", st.pa_kpa);
  requireFinite("JointInitialState.pb_kpa", st.pb_kpa);
  const double p_atm = j.dynamics.bundleA().atmosphericPa();
  if (st.pa_kpa * kPaPerKpa <= -p_atm || st.pb_kpa * kPaPerKpa <= -p_atm) {
    throw std::invalid_argument("JointInitialState: a pressure is at or below absolute zero");
  }
  j.state = {st.q_rad, j.dynamics.locked() ? 0.0 : st.qd_rad_s, st.pa_kpa * kPaPerKpa + p_atm,
             st.pb_kpa * kPaPerKpa + p_atm};
  j.drive.reset();
  j.dynamics.human().reset(j.state.q_rad, j.state.qd_rad_s);
  refresh();
}

void SimulatedPlant::setJointLocked(std::size_t joint, bool locked) {
  Joint& j = at(joint);
  j.dynamics.setLocked(locked);
  if (locked) j.state.qd_rad_s = 0.0;
  refresh();
}

void SimulatedPlant::setFrictionless(bool frictionless) {
  for (auto& j : joints_) j.dynamics.setFrictionless(frictionless);
  refresh();
}

void SimulatedPlant::setGravity(double gravity_m_s2) {
  requireFinite("gravity_m_s2", gravity_m_s2);
  for (auto& j : joints_) j.dynamics.setGravity(gravity_m_s2);
  refresh();
}

EnergyBreakdown SimulatedPlant::energy(std::size_t joint) const {
  const Joint& j = at(joint);
  return j.dynamics.energy(j.state);
}

const JointForces& SimulatedPlant::lastForces(std::size_t joint) const { return at(joint).forces; }

const JointDynamics& SimulatedPlant::dynamics(std::size_t joint) const {
  return at(joint).dynamics;
}

core::ExchangeStatus SimulatedPlant::read(core::SensorFrame& out) noexcept {
  out = frame_;
  return core::ExchangeStatus::kOk;
}

core::ExchangeStatus SimulatedPlant::write(const core::CommandFrame& in) noexcept {
  const double t0_s = timeSeconds();
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    stepJoint(joints_[i], i < in.joint_count ? in.joints[i] : kSafeCommand, t0_s);
  }
  ++steps_;
  sampleFrame();
  return core::ExchangeStatus::kOk;
}

void SimulatedPlant::stepJoint(Joint& j, const core::JointCommand& cmd, double t0_s) noexcept {
  if (cmd.enable) j.dynamics.human().deviceStarted(t0_s);
  const JointDynamics& dyn = j.dynamics;
  const BundleDrive da = dyn.bundleA().resolve(cmd.bundle_a);
  const BundleDrive db = dyn.bundleB().resolve(cmd.bundle_b);
  j.drive.beginPeriod(cmd.enable, cmd.motor_torque_nm);

  // The target and the motor torque are needed at 2 substeps + 1 distinct stage times: computing
  // them once per time, not per stage, saves a third of the trigonometry.
  const bool active = dyn.human().params().mode == HumanMode::kActivePatient;
  const double half = 0.5 * substep_s_;
  const HumanParams& human = dyn.human().params();
  for (std::size_t i = 0; i < stage_targets_.size(); ++i) {
    const double t_s = t0_s + static_cast<double>(i) * half;
    stage_targets_[i] = active ? dyn.human().target().at(t_s) : TargetPoint{};
    stage_spasm_nm_[i] = human.spasmTorqueNm(t_s);
  }
  auto inputs = [&](std::size_t i) {
    return StageInputs{j.drive.torqueAtStageNm(i), stage_targets_[i], stage_spasm_nm_[i]};
  };

  JointState s = j.state;
  const double h = substep_s_;
  const auto substeps = static_cast<std::size_t>(config_.integrator.substeps);
  for (std::size_t k = 0; k < substeps; ++k) {
    const StageInputs in0 = inputs(2 * k);
    const StageInputs in1 = inputs(2 * k + 1);
    const StageInputs in2 = inputs(2 * k + 2);
    const JointDerivative d1 = dyn.evaluate(s, in0, da, db, nullptr);
    const JointDerivative d2 = dyn.evaluate(axpy(s, half, d1), in1, da, db, nullptr);
    const JointDerivative d3 = dyn.evaluate(axpy(s, half, d2), in1, da, db, nullptr);
    const JointDerivative d4 = dyn.evaluate(axpy(s, h, d3), in2, da, db, nullptr);
    const double w = h / 6.0;
    s.q_rad += w * (d1.q_rate + 2.0 * d2.q_rate + 2.0 * d3.q_rate + d4.q_rate);
    s.qd_rad_s += w * (d1.qd_rate + 2.0 * d2.qd_rate + 2.0 * d3.qd_rate + d4.qd_rate);
    s.pa_abs_pa += w * (d1.pa_rate + 2.0 * d2.pa_rate + 2.0 * d3.pa_rate + d4.pa_rate);
    s.pb_abs_pa += w * (d1.pb_rate + 2.0 * d2.pb_rate + 2.0 * d3.pb_rate + d4.pb_rate);
  }
  j.state = s;
  j.drive.endPeriod();
  j.dynamics.human().record(s.q_rad, s.qd_rad_s);
  // The truth at the new plant time, from the same model the integrator used.
  (void)dyn.evaluate(s, inputs(stage_targets_.size() - 1), da, db, &j.forces);
}

void SimulatedPlant::refresh() {
  const double t_s = timeSeconds();
  for (auto& j : joints_) {
    const JointDynamics& dyn = j.dynamics;
    const bool active = dyn.human().params().mode == HumanMode::kActivePatient;
    const StageInputs in{j.drive.torqueNm(), active ? dyn.human().target().at(t_s) : TargetPoint{},
                         dyn.human().params().spasmTorqueNm(t_s)};
    (void)dyn.evaluate(j.state, in, BundleDrive{}, BundleDrive{}, &j.forces);
  }
  sampleFrame();
}

void SimulatedPlant::sampleFrame() noexcept {
  frame_.timestamp_ns = timeNs();
  frame_.sequence = steps_;
  frame_.joint_count = joints_.size();
  frame_.truth_valid = true;
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    const Joint& j = joints_[i];
    const double p_atm = j.dynamics.bundleA().atmosphericPa();
    const double pa_kpa = (j.state.pa_abs_pa - p_atm) / kPaPerKpa;
    const double pb_kpa = (j.state.pb_abs_pa - p_atm) / kPaPerKpa;
    auto& sens = frame_.joints[i];
    sens.q_rad = sensors_.angleRad(j.state.q_rad);
    sens.pa_kpa = sensors_.pressureKpa(pa_kpa);
    sens.pb_kpa = sensors_.pressureKpa(pb_kpa);
    sens.motor_torque_actual_nm = j.drive.torqueNm();
    sens.motor_velocity_rad_s = j.dynamics.gearRatio() * j.state.qd_rad_s;
    // The motor's own encoder (0x6064), 4096 lines x 4 at the motor axis, origin at q = 0: the
    // simulated belt is rigid, so it agrees with the joint encoder through the gear ratio.
    constexpr double kMotorCountRad = 2.0 * std::numbers::pi / 16384.0;
    sens.motor_position_rad =
        std::round(j.dynamics.gearRatio() * j.state.q_rad / kMotorCountRad) * kMotorCountRad;
    sens.motor_position_valid = true;
    sens.drive_state = j.drive.state();
    sens.drive_error_code = 0;
    auto& truth = frame_.truth[i];
    truth.q_rad = j.state.q_rad;
    truth.qd_rad_s = j.state.qd_rad_s;
    truth.qdd_rad_s2 = j.forces.qdd_rad_s2;
    truth.pa_kpa = pa_kpa;
    truth.pb_kpa = pb_kpa;
    truth.motor_torque_nm = j.drive.torqueNm();
    truth.interaction_torque_nm = j.forces.human_nm;
    truth.pneumatic_torque_nm = j.forces.pneumatic_nm;
  }
}

}  // namespace hybridarm::device
