#pragma once
/// How the real-time loop is doing: what it was granted at start (SCHED_FIFO, mlockall, CPU
/// affinity, each with the errno text when refused), its counters and its timing histograms.
/// LoopStatus is a plain snapshot; LoopStatusBoard holds the live values as atomics, written by
/// the loop's thread and read by LoopStatusBoard::snapshot() from any thread.
/// Units: times ns. Thread: LoopStatusBoard's writers are the loop thread (or the thread running
/// ControlLoop::runCycles); snapshot() from any thread, allocates the message strings, may throw
/// std::bad_alloc. The counter and histogram writers are real-time safe; no throw.

#include <array>
#include <atomic>
#include <cstdint>
#include <string>

#include "core/rt/latency_stats.h"

namespace hybridarm::core {

/// Where the cycle's time comes from.
enum class ClockMode : std::uint8_t {
  kRealtime,   ///< CLOCK_MONOTONIC, absolute sleeps on a grid of periods
  kSimulated,  ///< no sleep: the loop clock advances by one period per cycle, as fast as it goes
};

/// The consumers of telemetry, one ring each.
enum class TelemetryChannel : std::uint8_t { kUi, kRecorder };
inline constexpr std::size_t kTelemetryChannelCount = 2;

/// One start-time request (SCHED_FIFO, mlockall or affinity) and its outcome.
struct GrantReport {
  bool requested = false;
  bool granted = false;
  int error_number = 0;  ///< errno of the refusal, 0 when granted or not requested
  std::string message;   ///< e.g. "SCHED_FIFO 40 refused: Operation not permitted (EPERM)"
};

struct LoopStatus {
  bool running = false;   ///< the loop thread is running cycles
  bool finished = false;  ///< the loop thread reached ControlLoopOptions::max_cycles
  ClockMode clock = ClockMode::kSimulated;
  int rt_priority = 0;  ///< the SCHED_FIFO priority asked for
  GrantReport rt_priority_report;
  GrantReport memory_lock_report;
  GrantReport affinity_report;
  bool rt_priority_granted = false;  ///< = rt_priority_report.granted
  bool memory_locked = false;        ///< = memory_lock_report.granted
  std::uint64_t cycles = 0;
  std::uint64_t overruns = 0;          ///< cycles that ended after the next deadline
  std::uint64_t missed_deadlines = 0;  ///< deadlines skipped to get back onto the grid
  std::uint64_t commands_dropped = 0;  ///< postCommand() on a full queue
  std::array<std::uint64_t, kTelemetryChannelCount> telemetry_dropped{};  ///< per channel
  LatencySummary wake_latency;  ///< actual wake minus absolute deadline
  LatencySummary compute;       ///< wake to the end of Plant::write()
};

struct LoopStatusBoard {
  /// One request's outcome as the loop thread publishes it. `what` must be a string literal.
  struct Grant {
    std::atomic<bool> requested{false};
    std::atomic<bool> granted{false};
    std::atomic<int> error_number{0};
    std::atomic<const char*> what{""};
  };

  Grant rt_priority;
  Grant memory_lock;
  Grant affinity;
  std::atomic<int> rt_priority_value{0};
  std::atomic<ClockMode> clock{ClockMode::kSimulated};
  std::atomic<bool> running{false};
  std::atomic<bool> finished{false};
  std::atomic<std::uint64_t> cycles{0};
  std::atomic<std::uint64_t> overruns{0};
  std::atomic<std::uint64_t> missed_deadlines{0};
  LatencyStats wake_latency;
  LatencyStats compute;

  /// Clears counters, histograms and grants for a new session; not while the loop runs.
  void resetForSession() noexcept;
  /// Counters and reports; the ring drop counts are the caller's to add.
  [[nodiscard]] LoopStatus snapshot() const;
};

}  // namespace hybridarm::core
