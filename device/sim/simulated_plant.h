#pragma once
/// The simulated exoskeleton: a core::Plant whose write() advances the forward dynamics of its
/// joints (joint_dynamics.h) by exactly one control period with a fixed number of RK4 sub-steps,
/// and whose read() returns the sensors and the truth (Qh, exact state) sampled at the end of that
/// period. Plant time is steps x period in integer ns; nothing reads the wall clock. Deterministic
/// for a given SimConfig (seed included). Model and parameters: docs/simulation.md.
/// Units SI at the interface, pressures kPa gauge.
/// Thread and real-time safety: read() and write() are noexcept, allocate nothing, take no lock.
/// Everything else (construction, set*(), energy()) is for set-up, tests and the CLI: call it from
/// the thread that owns the plant, between exchanges. The constructor and the set*() methods throw
/// std::invalid_argument (a bad parameter, named) or std::out_of_range (a bad joint index).

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "core/plant/plant.h"
#include "core/profile/device_profile.h"
#include "device/sim/joint_dynamics.h"
#include "device/sim/motor_drive_sim.h"
#include "device/sim/sensor_model.h"
#include "device/sim/sim_config.h"

namespace hybridarm::device {

/// A joint's state to start from [rad, rad/s, kPa gauge].
struct JointInitialState {
  double q_rad = 0.0;
  double qd_rad_s = 0.0;
  double pa_kpa = 0.0;
  double pb_kpa = 0.0;
};

class SimulatedPlant final : public core::Plant {
 public:
  /// Simulates config.joint_names of `profile`. Every joint starts at rest in the middle of its
  /// range, pressures 0 kPa, load exoskeleton, nobody in it, drive disabled, valves closed.
  explicit SimulatedPlant(const core::DeviceProfile& profile, SimConfig config = {});

  [[nodiscard]] std::string_view name() const noexcept override { return "sim"; }
  [[nodiscard]] std::size_t jointCount() const noexcept override { return joints_.size(); }
  [[nodiscard]] double periodSeconds() const noexcept override {
    return config_.integrator.period_s;
  }
  /// The frame sampled at the end of the last write() (at construction: time 0). Always kOk.
  core::ExchangeStatus read(core::SensorFrame& out) noexcept override;
  /// Applies the commands (joints beyond in.joint_count get the safe default: drive disabled,
  /// valves closed; non-finite values count as 0) and advances one period. Always kOk.
  core::ExchangeStatus write(const core::CommandFrame& in) noexcept override;

  /// Index of a simulated joint by profile name; throws std::out_of_range.
  [[nodiscard]] std::size_t jointIndex(std::string_view joint_name) const;
  void setLoad(std::size_t joint, LoadChoice load);
  void setHuman(std::size_t joint, const HumanParams& params);
  void setTarget(std::size_t joint, const TargetMotion& target);
  /// Sets q, q', pressures; resets the motor's torque lag and the patient's delay line, resamples
  /// the sensors. Plant time is unchanged. Throws std::invalid_argument for a non-finite value.
  void setJointState(std::size_t joint, const JointInitialState& state);
  /// Bench fixture: the joint clamped at its present angle (q' = q'' = 0) while the rest runs.
  void setJointLocked(std::size_t joint, bool locked);
  /// Validation switches for every joint: no joint friction (11) and a loss-free gearhead (e = 1).
  void setFrictionless(bool frictionless);
  void setGravity(double gravity_m_s2);

  [[nodiscard]] EnergyBreakdown energy(std::size_t joint) const;
  /// The torques of the evaluation at the end of the last period.
  [[nodiscard]] const JointForces& lastForces(std::size_t joint) const;
  [[nodiscard]] const JointDynamics& dynamics(std::size_t joint) const;
  [[nodiscard]] const SimConfig& config() const noexcept { return config_; }
  [[nodiscard]] std::uint64_t stepCount() const noexcept { return steps_; }
  [[nodiscard]] std::int64_t timeNs() const noexcept {
    return static_cast<std::int64_t>(steps_) * period_ns_;
  }
  [[nodiscard]] double timeSeconds() const noexcept {
    return static_cast<double>(timeNs()) * 1.0e-9;
  }

 private:
  struct Joint {
    JointDynamics dynamics;
    MotorDriveSim drive;
    JointState state;
    JointForces forces;
  };

  void checkStability(const Joint& joint) const;
  [[nodiscard]] Joint& at(std::size_t joint);
  [[nodiscard]] const Joint& at(std::size_t joint) const;
  void stepJoint(Joint& joint, const core::JointCommand& cmd, double t0_s) noexcept;
  /// After a set-up change: the truth torques re-evaluated at the present state, sensors resampled
  /// (which draws noise: the same sequence of set-up calls gives the same stream).
  void refresh();
  void sampleFrame() noexcept;

  SimConfig config_;
  std::int64_t period_ns_ = 0;
  double substep_s_ = 0.0;
  std::vector<Joint> joints_;
  std::vector<TargetPoint> stage_targets_;  // target at the 2 substeps + 1 stage times of a period
  std::vector<double> stage_spasm_nm_;      // the spasm at the same times
  SensorModel sensors_;
  core::SensorFrame frame_;
  std::uint64_t steps_ = 0;
};

}  // namespace hybridarm::device
