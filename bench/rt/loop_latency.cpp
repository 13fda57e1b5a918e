// Runs the control loop on the real clock (default 1 kHz, SCHED_FIFO 40, mlockall) with the
// passive handler and the loop's test plant for a given time, consuming telemetry in this thread
// as `hybridarm-cli run` does, and prints wake-up latency and cycle compute time.
// The lines starting "wake_latency_us" and "overruns" are parsed by
// scripts/latency_vs_cyclictest.sh; keep their format.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>

#include "core/rt/headless_run.h"
#include "core/rt/passive_handler.h"
#include "tests/core/rt/loop_test_plant.h"

namespace {

using hybridarm::core::HeadlessRunOptions;
using hybridarm::core::HeadlessRunSummary;
using hybridarm::core::LatencySummary;

void printUsage() {
  std::puts(
      "usage: loop_latency [--duration S] [--rate HZ] [--priority P] [--cpu N] [--no-mlock]\n"
      "  --duration S   run time in seconds (default 10)\n"
      "  --rate HZ      loop rate (default 1000)\n"
      "  --priority P   SCHED_FIFO priority 1..49 (default 40)\n"
      "  --cpu N        pin the loop thread to CPU N (default: any)\n"
      "  --no-mlock     do not call mlockall");
}

void printLine(const char* label, const LatencySummary& s) {
  std::printf("%s min %.1f p50 %.1f p99 %.1f p99.9 %.1f max %.1f mean %.2f count %llu\n", label,
              static_cast<double>(s.min_ns) / 1e3, static_cast<double>(s.p50_ns) / 1e3,
              static_cast<double>(s.p99_ns) / 1e3, static_cast<double>(s.p999_ns) / 1e3,
              static_cast<double>(s.max_ns) / 1e3, s.mean_ns / 1e3,
              static_cast<unsigned long long>(s.count));
}

}  // namespace

int main(int argc, char** argv) {
  HeadlessRunOptions options;
  options.realtime = true;
  options.duration_s = 10.0;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string_view arg = argv[i];
      const bool has_value = i + 1 < argc;
      if (arg == "--duration" && has_value) {
        options.duration_s = std::stod(argv[++i]);
      } else if (arg == "--rate" && has_value) {
        options.loop.rate_hz = std::stod(argv[++i]);
      } else if (arg == "--priority" && has_value) {
        options.loop.rt_priority = std::stoi(argv[++i]);
      } else if (arg == "--cpu" && has_value) {
        options.loop.cpu = std::stoi(argv[++i]);
      } else if (arg == "--no-mlock") {
        options.loop.lock_memory = false;
      } else {
        printUsage();
        return arg == "--help" ? EXIT_SUCCESS : EXIT_FAILURE;
      }
    }
    hybridarm::core::test::LoopTestPlant plant(1, 1.0 / options.loop.rate_hz);
    hybridarm::core::PassiveHandler handler;
    const HeadlessRunSummary summary = hybridarm::core::runHeadless(plant, handler, options);
    const auto& loop = summary.loop;
    std::printf("loop_latency: %.1f s at %.0f Hz\n", summary.loop_time_s, options.loop.rate_hz);
    std::printf("rt: %s\n", loop.rt_priority_report.message.c_str());
    std::printf("memory: %s\n", loop.memory_lock_report.message.c_str());
    std::printf("affinity: %s\n", loop.affinity_report.message.c_str());
    printLine("wake_latency_us", loop.wake_latency);
    printLine("compute_us", loop.compute);
    std::printf("overruns %llu missed_deadlines %llu cycles %llu telemetry_dropped %llu\n",
                static_cast<unsigned long long>(loop.overruns),
                static_cast<unsigned long long>(loop.missed_deadlines),
                static_cast<unsigned long long>(loop.cycles),
                static_cast<unsigned long long>(loop.telemetry_dropped[0]));
    std::printf("histogram_overflows %llu (>= 10 ms)\n",
                static_cast<unsigned long long>(loop.wake_latency.overflow_count));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "loop_latency: %s\n", e.what());
    return EXIT_FAILURE;
  }
  return EXIT_SUCCESS;
}
