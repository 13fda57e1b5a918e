// One plant step: write() (one 1 ms control period, its RK4 sub-steps, sensor sampling) plus the
// read() that follows, as the real-time loop calls them. Target: <= 1 us (issue 3).

#include <benchmark/benchmark.h>

#include "core/model/units.h"
#include "core/profile/device_profile.h"
#include "device/sim/simulated_plant.h"

namespace hybridarm::device {
namespace {

const core::DeviceProfile& profile() {
  static const core::DeviceProfile p = core::defaultProfile();
  return p;
}

void runSteps(benchmark::State& state, SimulatedPlant& plant, core::CommandFrame cmd) {
  core::SensorFrame frame;
  for (auto _ : state) {
    plant.write(cmd);
    plant.read(frame);
    benchmark::DoNotOptimize(frame);
  }
  state.SetItemsProcessed(state.iterations());
}

/// The busiest case: the patient sweeping (target trigonometry every stage), both regulator nodes
/// controlling, the motor enabled; substeps from the argument.
void BM_PlantStepActivePatient(benchmark::State& state) {
  SimConfig config;
  config.integrator.substeps = static_cast<int>(state.range(0));
  SimulatedPlant plant(profile(), config);
  HumanParams human;
  human.mode = HumanMode::kActivePatient;
  plant.setHuman(0, human);
  TargetMotion target;
  target.kind = TargetKind::kHarmonicSweep;
  target.sweep.q0_rad = core::degToRad(235.0);
  target.sweep.qm_rad = core::degToRad(40.0);
  target.sweep.omega_end_rad_s =
      1.0;  // constant 1 rad/s, so the motion stays the same however long
  plant.setTarget(0, target);
  core::CommandFrame cmd;
  cmd.joint_count = 1;
  cmd.joints[0].enable = true;
  cmd.joints[0].motor_torque_nm = 0.1;
  cmd.joints[0].bundle_a.mode = core::BundleCommandMode::kPressureSetpoint;
  cmd.joints[0].bundle_a.pressure_setpoint_kpa = 100.0;
  cmd.joints[0].bundle_b.mode = core::BundleCommandMode::kPressureSetpoint;
  cmd.joints[0].bundle_b.pressure_setpoint_kpa = 50.0;
  runSteps(state, plant, cmd);
}
BENCHMARK(BM_PlantStepActivePatient)->Arg(2)->Arg(4);

/// The arm hanging with the drives passive and valves closed: the cheapest realistic step.
void BM_PlantStepPassiveArm(benchmark::State& state) {
  SimulatedPlant plant(profile());
  plant.setLoad(0, LoadChoice::kExoskeletonWithArm);
  HumanParams human;
  human.mode = HumanMode::kPassiveArm;
  plant.setHuman(0, human);
  plant.setJointState(0, {core::degToRad(235.0), 1.0, 100.0, 400.0});
  core::CommandFrame cmd;
  cmd.joint_count = 1;
  runSteps(state, plant, cmd);
}
BENCHMARK(BM_PlantStepPassiveArm);

}  // namespace
}  // namespace hybridarm::device

BENCHMARK_MAIN();
