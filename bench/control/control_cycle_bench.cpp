// One full control cycle of the therapy handler while driving: estimator, hybrid controller,
// pressure allocation, pressure loops, safety supervisor and black box (#4: target <= 1 us).
#include <benchmark/benchmark.h>

#include <cmath>

#include "core/control/therapy_handler.h"
#include "core/model/units.h"
#include "core/safety/safety_limits.h"

namespace {

using namespace hybridarm::core;

/// Runs the handler's cycle on sensors that move as a healthy device's do. The counters say
/// whether the supervisor let the controller drive to the end: a cycle of the safe state is
/// cheaper, and a bench that faults measures the wrong thing (the pressure sensors' freeze rule
/// of #16 faulted this bench's constant bundle-a reading for a while, unseen).
void runTherapyCycles(benchmark::State& state, const ControllerConfig& config) {
  const DeviceProfile profile = defaultProfile();
  const JointProfile& j2 = profile.joints.front();
  const double n = j2.params.drive_train.gearRatio();
  TherapyHandlerOptions options;
  options.start_on_session_start = true;
  TherapyHandler handler(profile, config, defaultSafetyLimits(j2), 1e-3, options);
  handler.onStart({1e-3, 1, true});
  SensorFrame frame;
  frame.joint_count = 1;
  frame.joints[0] = {degToRad(235.0), 0.0, 350.0, 0.0, 0.0, DriveState::kEnabled, 0};
  CommandFrame out;
  ControllerOutputs outputs;
  CycleInput in;
  in.period_s = 1e-3;
  in.sensors = &frame;
  std::uint64_t cycle = 0;
  // The sensors follow a slow sine so that the estimator, the walls and the limits see motion.
  const auto one_cycle = [&] {
    ++cycle;
    const double t = static_cast<double>(cycle) * 1e-3;
    frame.sequence = cycle;
    frame.timestamp_ns = static_cast<std::int64_t>(cycle) * 1'000'000;
    // A drive that follows its command exactly, and sensors that move: what the supervisor's
    // plausibility and follow checks expect of a healthy device.
    frame.joints[0].q_rad = degToRad(235.0) + 0.3 * std::sin(t);
    frame.joints[0].pa_kpa = 20.0 + 2.0 * std::sin(2.0 * t);
    frame.joints[0].pb_kpa = 350.0 + 5.0 * std::sin(3.0 * t);
    frame.joints[0].motor_position_rad = n * frame.joints[0].q_rad;
    frame.joints[0].motor_position_valid = true;
    frame.joints[0].motor_torque_actual_nm = out.joints[0].motor_torque_nm;
    frame.joints[0].motor_velocity_rad_s = 20.0 * 0.3 * std::cos(t);
    frame.joints[0].drive_state =
        out.joints[0].enable ? DriveState::kEnabled : DriveState::kDisabled;
    in.cycle = cycle;
    in.loop_time_ns = frame.timestamp_ns;
    out = CommandFrame{};
    out.joint_count = 1;
    outputs = ControllerOutputs{};
    handler.onCycle(in, out, outputs);
  };
  // Armed, started and past the enable ramp before the clock runs: the timed cycles drive.
  for (int i = 0; i < 500; ++i) one_cycle();
  for (auto _ : state) {
    one_cycle();
    benchmark::DoNotOptimize(out);
    benchmark::DoNotOptimize(outputs);
  }
  state.counters["running"] = handler.supervisor().controllerMayDrive() ? 1.0 : 0.0;
  state.counters["fault"] = static_cast<double>(handler.supervisor().status().fault);
  if (!handler.supervisor().controllerMayDrive())
    state.SkipWithError("the supervisor stopped the controller: this would time its safe state");
}

void BM_TherapyCycleRobotInCharge(benchmark::State& state) {
  ControllerConfig config;
  config.mode = ControlMode::kRobotInCharge;
  config.stiffness_nm_per_rad = 300.0;
  config.damping_nms_per_rad = 10.0;
  config.use_arm_load = true;
  config.trajectory = {TrajectoryKind::kSweep,
                       degToRad(235.0),
                       degToRad(40.0),
                       1.0,
                       6.0,
                       5.0,
                       degToRad(235.0),
                       0.0,
                       1.0};
  runTherapyCycles(state, config);
}
BENCHMARK(BM_TherapyCycleRobotInCharge);

/// Patient in charge with the friction observer (#20): the second estimator on the motor's
/// encoder.
void BM_TherapyCyclePatientInChargeObserved(benchmark::State& state) {
  ControllerConfig config;
  config.mode = ControlMode::kPatientInCharge;
  config.trajectory.kind = TrajectoryKind::kHold;
  config.trajectory.q_from_rad = degToRad(235.0);
  config.observe_friction = true;
  runTherapyCycles(state, config);
}
BENCHMARK(BM_TherapyCyclePatientInChargeObserved);

}  // namespace

BENCHMARK_MAIN();
