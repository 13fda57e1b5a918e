// One cycle of the control loop on the simulated clock with the loop's test plant and the
// passive handler: the loop's own overhead (e-stop read, queue poll, exchange, telemetry to two
// rings, two clock reads, statistics), with nothing of a controller in it.
#include <benchmark/benchmark.h>

#include <array>
#include <cstdint>

#include "core/rt/control_loop.h"
#include "core/rt/passive_handler.h"
#include "tests/core/rt/loop_test_plant.h"

namespace {

using hybridarm::core::ClockMode;
using hybridarm::core::ControlLoop;
using hybridarm::core::ControlLoopOptions;
using hybridarm::core::PassiveHandler;
using hybridarm::core::SpscRing;
using hybridarm::core::TelemetryChannel;
using hybridarm::core::TelemetrySample;
using hybridarm::core::test::LoopTestPlant;

constexpr std::int64_t kCyclesPerDrain = 1024;  // half a ring: never full, never dropping

ControlLoopOptions simulated() {
  ControlLoopOptions options;
  options.clock = ClockMode::kSimulated;
  return options;
}

void drain(ControlLoop& loop, std::array<TelemetrySample, 64>& buffer) {
  for (const TelemetryChannel channel : {TelemetryChannel::kUi, TelemetryChannel::kRecorder}) {
    SpscRing<TelemetrySample>& ring = loop.telemetry(channel);
    while (ring.popBatch(buffer) > 0) {
    }
  }
}

// Rings drained (outside the timing) every 1024 cycles, so every push copies the sample in.
void BM_LoopCycleSimulatedClock(benchmark::State& state) {
  LoopTestPlant plant(static_cast<std::size_t>(state.range(0)));
  PassiveHandler handler;
  ControlLoop loop(plant, handler, simulated());
  std::array<TelemetrySample, 64> buffer{};
  loop.runCycles(1);
  for (auto _ : state) {
    loop.runCycles(kCyclesPerDrain);
    state.PauseTiming();
    drain(loop, buffer);
    state.ResumeTiming();
  }
  state.SetItemsProcessed(state.iterations() * kCyclesPerDrain);
  // Seconds per cycle, printed with an SI prefix (e.g. "150n").
  state.counters["s_per_cycle"] = benchmark::Counter(
      static_cast<double>(kCyclesPerDrain),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_LoopCycleSimulatedClock)->Arg(1)->Arg(4);

// Nobody drains: every push finds its ring full and only counts the drop.
void BM_LoopCycleRingsFull(benchmark::State& state) {
  LoopTestPlant plant(1);
  PassiveHandler handler;
  ControlLoop loop(plant, handler, simulated());
  loop.runCycles(4096);
  for (auto _ : state) loop.runCycles(1);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_LoopCycleRingsFull);

void BM_TelemetryRingPushPop(benchmark::State& state) {
  SpscRing<TelemetrySample> ring(2048);
  TelemetrySample in;
  TelemetrySample out;
  for (auto _ : state) {
    ring.push(in);
    ring.pop(out);
    benchmark::DoNotOptimize(out);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_TelemetryRingPushPop);

}  // namespace

BENCHMARK_MAIN();
