// One full control cycle of the therapy handler while driving: estimator, hybrid controller,
// pressure allocation, pressure loops, safety supervisor and black box (#4: target <= 1 us).
#include <benchmark/benchmark.h>

#include <cmath>

#include "core/control/therapy_handler.h"
#include "core/model/units.h"
#include "core/safety/safety_limits.h"

namespace {

using namespace hybridarm::core;

void BM_TherapyCycleRobotInCharge(benchmark::State& state) {
  const DeviceProfile profile = defaultProfile();
  const JointProfile& j2 = profile.joints.front();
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
  for (auto _ : state) {
    ++cycle;
    const double t = static_cast<double>(cycle) * 1e-3;
    frame.sequence = cycle;
    frame.timestamp_ns = static_cast<std::int64_t>(cycle) * 1'000'000;
    // A drive that follows its command exactly, and sensors that move: what the supervisor's
    // plausibility and follow checks expect of a healthy device.
    frame.joints[0].q_rad = degToRad(235.0) + 0.3 * std::sin(t);
    frame.joints[0].pb_kpa = 350.0 + 5.0 * std::sin(3.0 * t);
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
    benchmark::DoNotOptimize(out);
    benchmark::DoNotOptimize(outputs);
  }
  state.counters["running"] = handler.supervisor().controllerMayDrive() ? 1.0 : 0.0;
  state.counters["fault"] = static_cast<double>(handler.supervisor().status().fault);
}
BENCHMARK(BM_TherapyCycleRobotInCharge);

}  // namespace

BENCHMARK_MAIN();
