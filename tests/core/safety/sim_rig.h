#pragma once
// The supervisor in closed loop with the simulated exoskeleton, through the real ControlLoop on its
// simulated clock: a test cycle handler runs a simple control law while the supervisor lets it
// drive, then SafetySupervisor::apply(), and logs every cycle (truth and command). A Plant
// decorator corrupts what the plant returns: NaN, a frozen frame, missed reads.
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <vector>

#include "core/model/joint_model.h"
#include "core/model/units.h"
#include "core/rt/control_loop.h"
#include "core/safety/safety_supervisor.h"
#include "device/sim/simulated_plant.h"

namespace hybridarm::core::testing {

/// Wraps a plant; from a read index on, corrupts what read() returns.
class FaultyPlant final : public Plant {
 public:
  explicit FaultyPlant(Plant& inner) : inner_(inner) {}
  [[nodiscard]] std::string_view name() const noexcept override { return "faulty"; }
  [[nodiscard]] std::size_t jointCount() const noexcept override { return inner_.jointCount(); }
  [[nodiscard]] double periodSeconds() const noexcept override { return inner_.periodSeconds(); }

  ExchangeStatus read(SensorFrame& out) noexcept override {
    const std::int64_t i = reads_++;
    if (missed_from >= 0 && i >= missed_from) {
      out = last_;  // the previous frame is kept
      return ExchangeStatus::kMissed;
    }
    const ExchangeStatus s = inner_.read(out);
    if (freeze_from >= 0 && i >= freeze_from) {
      // The link repeats the last frame's readings while its header (sequence, time) advances.
      out.joints = last_.joints;
    }
    if (angle_freeze_from >= 0 && i >= angle_freeze_from) {
      out.joints[0].q_rad = last_.joints[0].q_rad;  // the joint encoder alone stops
    }
    if (pb_freeze_from >= 0 && i >= pb_freeze_from) {
      out.joints[0].pb_kpa = last_.joints[0].pb_kpa;  // bundle b's pressure sensor alone stops
    }
    out.emergency_stop_contact = contact_from >= 0 && i >= contact_from;
    if (nan_from >= 0 && i >= nan_from)
      out.joints[0].q_rad = std::numeric_limits<double>::quiet_NaN();
    last_ = out;
    return s;
  }
  ExchangeStatus write(const CommandFrame& in) noexcept override { return inner_.write(in); }

  std::int64_t nan_from = -1;
  std::int64_t freeze_from = -1;
  std::int64_t angle_freeze_from = -1;
  std::int64_t pb_freeze_from = -1;
  std::int64_t contact_from = -1;  ///< the device's e-stop contact pressed from this read on
  std::int64_t missed_from = -1;

 private:
  Plant& inner_;
  std::int64_t reads_ = 0;
  SensorFrame last_;
};

/// The pressure of bundle b that balances the load's gravity (10) at q with pa = 0, by (1)-(3):
/// Qp is affine in pb, so two evaluations give it [kPa].
inline double balancePbKpa(const JointProfile& j, const LoadParams& load, double q_rad) {
  const auto& g = j.params.geometry;
  const BundleMounting m{g.bundle_q_min_rad, g.bundle_q_max_rad};
  const double qg = gravityTorque(load, 9.81, q_rad);
  const double q0 =
      pneumaticTorque(j.params.pneumatics, g.pulley_radius_m, m, 0.0, 0.0, q_rad).torque_nm;
  const double q1 =
      pneumaticTorque(j.params.pneumatics, g.pulley_radius_m, m, 0.0, 100.0, q_rad).torque_nm;
  return std::max(0.0, (qg - q0) / (q1 - q0) * 100.0);
}

/// One cycle as the tests look at it.
struct CycleRow {
  std::uint64_t cycle = 0;
  SupervisorState state = SupervisorState::kDisabled;
  FaultCode fault = FaultCode::kNone;
  std::uint32_t limits = 0;
  double q_rad = 0.0;     ///< truth, at the start of the cycle
  double qd_rad_s = 0.0;  ///< truth
  double qd_estimate_rad_s = 0.0;
  double pa_kpa = 0.0;           ///< truth
  double pb_kpa = 0.0;           ///< truth
  bool enable = false;           ///< as sent
  double torque_nm = 0.0;        ///< as sent
  double motor_torque_nm = 0.0;  ///< truth: what the motor delivered at the start of the cycle
  SafeStatePhase phase = SafeStatePhase::kHold;
  BundleCommand bundle_a;  ///< as sent
  BundleCommand bundle_b;  ///< as sent
};

/// The control law a test runs while the supervisor lets it drive.
using ControlLaw = std::function<void(const SensorFrame&, JointCommand&)>;

class SupervisedHandler final : public CycleHandler {
 public:
  SupervisedHandler(const JointProfile& joint, const SafetyLimits& limits)
      : supervisor(joint, limits, 1e-3) {
    rows.reserve(200000);
  }
  void onCycle(const CycleInput& in, CommandFrame& out,
               ControllerOutputs& /*outputs*/) noexcept override {
    if (supervisor.controllerMayDrive() && law) law(*in.sensors, out.joints[0]);
    supervisor.apply(in, out);
    const SupervisorStatus& s = supervisor.status();
    const JointTruth& t = in.sensors->truth[0];
    rows.push_back({in.cycle, s.state, s.fault, s.active_limits, t.q_rad, t.qd_rad_s,
                    s.velocity_estimate_rad_s, t.pa_kpa, t.pb_kpa, out.joints[0].enable,
                    out.joints[0].motor_torque_nm, t.motor_torque_nm, s.phase,
                    out.joints[0].bundle_a, out.joints[0].bundle_b});
  }
  SafetySupervisor supervisor;
  ControlLaw law;
  std::vector<CycleRow> rows;
};

struct RigOptions {
  device::SimConfig sim;
  device::LoadChoice load = device::LoadChoice::kExoskeleton;
  double q0_deg = 235.0;
  double pa0_kpa = 0.0;
  double pb0_kpa = 0.0;
};

class SimRig {
 public:
  explicit SimRig(const RigOptions& o = {}, const SafetyLimits* limits = nullptr)
      : profile_(defaultProfile()),
        plant(profile_, o.sim),
        faulty(plant),
        handler(profile_.joints.at(0),
                limits != nullptr ? *limits : defaultSafetyLimits(profile_.joints.at(0))),
        loop_(std::make_unique<ControlLoop>(faulty, handler, loopOptions())) {
    plant.setLoad(0, o.load);
    plant.setJointState(0, {degToRad(o.q0_deg), 0.0, o.pa0_kpa, o.pb0_kpa});
  }

  static ControlLoopOptions loopOptions() {
    ControlLoopOptions l;
    l.clock = ClockMode::kSimulated;
    l.request_rt_priority = false;
    l.lock_memory = false;
    l.telemetry_buffer_s = 0.05;
    return l;
  }

  void run(std::uint64_t cycles) { loop_->runCycles(cycles); }
  /// Runs until `done(last row)` or `max` cycles; returns the cycles run.
  template <typename Pred>
  std::uint64_t runUntil(Pred done, std::uint64_t max) {
    for (std::uint64_t i = 0; i < max; ++i) {
      run(1);
      if (done(rows().back())) return i + 1;
    }
    return max;
  }
  void request(SupervisorRequest r) { handler.supervisor.request(r); }
  void emergencyStop() { loop_->requestEmergencyStop(); }
  /// Settles, arms and starts (22 cycles); the law drives from the next cycle.
  void armAndStart() {
    run(20);
    request(SupervisorRequest::kArm);
    run(1);
    request(SupervisorRequest::kStart);
    run(1);
  }
  [[nodiscard]] const std::vector<CycleRow>& rows() const { return handler.rows; }
  [[nodiscard]] const SupervisorStatus& status() const { return handler.supervisor.status(); }
  [[nodiscard]] const SafetyLimits& limits() const { return handler.supervisor.limits(); }
  [[nodiscard]] const JointProfile& joint() const { return profile_.joints.at(0); }
  /// Index of the first row at or after `from` that satisfies `pred`, or rows().size().
  template <typename Pred>
  [[nodiscard]] std::size_t find(Pred pred, std::size_t from = 0) const {
    for (std::size_t i = from; i < rows().size(); ++i) {
      if (pred(rows()[i])) return i;
    }
    return rows().size();
  }

 private:
  DeviceProfile profile_;

 public:
  device::SimulatedPlant plant;
  FaultyPlant faulty;
  SupervisedHandler handler;

 private:
  std::unique_ptr<ControlLoop> loop_;
};

}  // namespace hybridarm::core::testing
