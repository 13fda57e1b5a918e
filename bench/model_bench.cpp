// One evaluation of the whole joint model: Qr (9)-(13), Qp (1)-(3), Qe (15) and Qm (16).
// Target: <= 100 ns on the project's 2-core VM (docs/performance.md).
#include <benchmark/benchmark.h>

#include "core/analysis/imposed_motion.h"
#include "core/model/units.h"
#include "core/profile/device_profile.h"

namespace {

using namespace hybridarm::core;

void BM_EvaluateJoint(benchmark::State& state) {
  const DeviceProfile profile = defaultProfile();
  const JointProfile& j2 = profile.joints.front();
  HarmonicSweep motion;
  motion.q0_rad = degToRad(235.0);
  motion.qm_rad = degToRad(40.0);
  EvaluationConditions cond;
  cond.gear_ratio = j2.params.drive_train.gearRatio();
  cond.c = 1.0 / j2.params.drive_train.gearhead_efficiency;
  cond.mounting = motion.paperMounting();
  cond.pa_kpa = 300.0;
  // 1024 precomputed states along the paper's motion, so the benchmark measures the model and not
  // the trigonometry of (6)-(8).
  std::vector<JointKinematics> states;
  for (int i = 0; i < 1024; ++i) states.push_back(motion.at(1.0 + 5.0 * i / 1023.0));
  std::size_t i = 0;
  for (auto _ : state) {
    const JointTorques t =
        evaluateJoint(j2.params, j2.loads.exoskeleton_with_arm, cond, states[i++ & 1023u]);
    benchmark::DoNotOptimize(t);
  }
}
BENCHMARK(BM_EvaluateJoint);

}  // namespace

BENCHMARK_MAIN();
