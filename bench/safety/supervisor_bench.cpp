// SafetySupervisor::apply() per cycle, and BlackBox::record(): the supervisor's share of the 1 ms
// cycle. Target: apply() well under 1 us on the project's 2-core VM (docs/safety.md,
// docs/performance.md).
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/profile/device_profile.h"
#include "core/safety/black_box.h"
#include "core/safety/safety_supervisor.h"

namespace {

using namespace hybridarm::core;

constexpr double kPeriodS = 1.0e-3;
constexpr std::size_t kFrames = 2048;

/// One period (2.048 s) of a joint swinging from 187 to 285 deg at up to 2.6 rad/s, so that both
/// walls and the power-flow switch take their turns, with live sensor noise.
std::vector<SensorFrame> frames() {
  std::vector<SensorFrame> f(kFrames);
  const double w = 2.0 * std::numbers::pi / (static_cast<double>(kFrames) * kPeriodS);
  for (std::size_t i = 0; i < kFrames; ++i) {
    const double t = static_cast<double>(i) * kPeriodS;
    auto& s = f[i].joints[0];
    f[i].joint_count = 1;
    s.q_rad = 4.12 + 0.85 * std::sin(w * t);
    s.pa_kpa = 50.0 + ((i % 2) != 0 ? 0.25 : 0.0);
    s.pb_kpa = 300.0 - ((i % 3) != 0 ? 0.25 : 0.0);
    s.motor_velocity_rad_s = 20.0 * 0.85 * w * std::cos(w * t);
  }
  return f;
}

/// Runs the supervisor into Running on the first frames.
void start(SafetySupervisor& sup, std::vector<SensorFrame>& f, std::uint64_t& cycle) {
  for (int i = 0; i < 30; ++i) {
    if (i == 20) sup.request(SupervisorRequest::kArm);
    if (i == 25) sup.request(SupervisorRequest::kStart);
    SensorFrame& frame = f[cycle % kFrames];
    frame.sequence = cycle + 1;
    frame.joints[0].drive_state = DriveState::kDisabled;
    CycleInput in{cycle,
                  static_cast<std::int64_t>(cycle) * 1'000'000,
                  kPeriodS,
                  false,
                  ExchangeStatus::kOk,
                  ExchangeStatus::kOk,
                  &frame};
    CommandFrame cmd;
    cmd.joint_count = 1;
    sup.apply(in, cmd);
    ++cycle;
  }
}

void BM_ApplyRunning(benchmark::State& state) {
  const JointProfile joint = defaultProfile().joints.front();
  SafetySupervisor sup(joint, defaultSafetyLimits(joint), kPeriodS);
  auto f = frames();
  std::uint64_t cycle = 0;
  start(sup, f, cycle);
  if (!sup.controllerMayDrive()) state.SkipWithError("supervisor did not reach Running");
  CommandFrame cmd;
  cmd.joint_count = 1;
  for (auto _ : state) {
    SensorFrame& frame = f[cycle % kFrames];
    frame.sequence = cycle + 1;
    frame.joints[0].drive_state = DriveState::kEnabled;
    const CycleInput in{cycle,
                        static_cast<std::int64_t>(cycle) * 1'000'000,
                        kPeriodS,
                        false,
                        ExchangeStatus::kOk,
                        ExchangeStatus::kOk,
                        &frame};
    cmd.joints[0].enable = true;
    cmd.joints[0].motor_torque_nm = 0.3 * std::sin(static_cast<double>(cycle & 1023U) * 0.05);
    cmd.joints[0].bundle_b = {BundleCommandMode::kPressureSetpoint, 0.0, 0.0, 320.0};
    sup.apply(in, cmd);
    benchmark::DoNotOptimize(cmd);
    ++cycle;
  }
  if (!sup.controllerMayDrive()) state.SkipWithError("supervisor left Running");
}
BENCHMARK(BM_ApplyRunning);

void BM_ApplySafeState(benchmark::State& state) {
  // Fault latched: the brake / ramp / hold sequence every cycle.
  const JointProfile joint = defaultProfile().joints.front();
  SafetySupervisor sup(joint, defaultSafetyLimits(joint), kPeriodS);
  auto f = frames();
  std::uint64_t cycle = 0;
  start(sup, f, cycle);
  CommandFrame cmd;
  for (auto _ : state) {
    SensorFrame& frame = f[cycle % kFrames];
    frame.sequence = cycle + 1;
    const CycleInput in{cycle,
                        static_cast<std::int64_t>(cycle) * 1'000'000,
                        kPeriodS,
                        true,
                        ExchangeStatus::kOk,
                        ExchangeStatus::kOk,
                        &frame};
    cmd.joint_count = 1;
    sup.apply(in, cmd);
    benchmark::DoNotOptimize(cmd);
    ++cycle;
  }
}
BENCHMARK(BM_ApplySafeState);

void BM_BlackBoxRecord(benchmark::State& state) {
  BlackBox box(kPeriodS);
  TelemetrySample sample;
  SupervisorStatus status;
  for (auto _ : state) {
    ++sample.cycle;
    box.record(sample, status);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_BlackBoxRecord);

}  // namespace

BENCHMARK_MAIN();
