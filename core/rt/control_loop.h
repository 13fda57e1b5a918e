#pragma once
/// The real-time control loop (issue 3, section 3): once per period it reads the e-stop flag,
/// hands queued commands to the handler, reads the plant, asks the CycleHandler for commands,
/// writes them to the plant and publishes a TelemetrySample to each consumer's ring.
///
/// Clock modes. start() runs the cycles on the loop's own thread, on absolute CLOCK_MONOTONIC
/// deadlines (ClockMode::kRealtime) or without sleeping on a simulated clock that advances one
/// period per cycle (ClockMode::kSimulated). runCycles()/runFor() run the same cycle code on the
/// simulated clock synchronously in the caller's thread: deterministic, for tests and batch runs.
///
/// Real-time setup (realtime and simulated thread alike): the thread asks for SCHED_FIFO at
/// options.rt_priority, mlockall(MCL_CURRENT | MCL_FUTURE) and the CPU affinity; each refusal is
/// reported in status() with its errno text and the loop runs on without it.
///
/// Overrun: a cycle that ends after the next deadline is counted; the next cycle is released at
/// the first deadline of the grid after the cycle's end, the skipped deadlines are counted, and
/// no catch-up burst follows.
///
/// Units: rate Hz, times ns on the loop clock (CLOCK_MONOTONIC, or simulated from 0).
/// Thread: the owner thread calls start/stop/runCycles/runFor (not concurrently). Any thread may
/// call requestEmergencyStop/clearEmergencyStop/postCommand/status/cycles. Each telemetry ring
/// has one consumer thread. The cycle itself allocates nothing, takes no lock and makes no
/// syscall but the clock reads and the sleep. Plant and handler must outlive the loop.
/// Throws: the constructor std::invalid_argument for bad options or a plant whose period differs
/// from 1 / rate_hz; start()/runCycles() std::logic_error when misused, std::system_error if the
/// thread cannot be created. stop() and the destructor never throw.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <thread>

#include "core/plant/plant.h"
#include "core/rt/cycle_handler.h"
#include "core/rt/loop_command.h"
#include "core/rt/loop_status.h"
#include "core/rt/spsc_ring.h"
#include "core/rt/telemetry_sample.h"

namespace hybridarm::core {

struct ControlLoopOptions {
  double rate_hz = 1000.0;
  ClockMode clock = ClockMode::kRealtime;    ///< for start(); runCycles() is always simulated
  bool request_rt_priority = true;           ///< ask for SCHED_FIFO on the loop thread
  int rt_priority = 40;                      ///< SCHED_FIFO priority, 1..49 (kernel threads: 50+)
  bool lock_memory = true;                   ///< mlockall(MCL_CURRENT | MCL_FUTURE)
  int cpu = -1;                              ///< pin the loop thread to this CPU; -1: any
  double telemetry_buffer_s = 2.0;           ///< each telemetry ring holds at least this long
  std::size_t command_queue_capacity = 256;  ///< rounded up to a power of two
  std::size_t max_commands_per_cycle = 8;    ///< bounds the cycle's time under a command flood
  std::uint64_t max_cycles = 0;  ///< start(): the thread ends after this many cycles; 0: stop()
  /// At the end of a session (stop(), max_cycles) the loop runs on until the handler is
  /// readyToEnd(), at most this long: every orderly exit ramps and leaves the device with its
  /// safe frame (#16). Covers the supervisor's brake (2 s) and ramp (0.2 s).
  double wind_down_s = 3.0;
};

class ControlLoop {
 public:
  ControlLoop(Plant& plant, CycleHandler& handler, const ControlLoopOptions& options = {});
  ControlLoop(const ControlLoop&) = delete;
  ControlLoop& operator=(const ControlLoop&) = delete;
  ~ControlLoop();

  /// Starts the loop thread and returns once it has applied its real-time setup (status() then
  /// holds the grants); the handler's onStart() and the cycles follow on the loop thread. Throws
  /// std::logic_error while running or while a runCycles() session is open, std::system_error if
  /// the thread cannot be created.
  void start();
  /// Ends the session: the thread stops after its current cycle and is joined, or the open
  /// runCycles() session is closed; the handler's onStop() runs. Idempotent.
  void stop() noexcept;
  /// Runs n cycles now on the simulated clock in the caller's thread, continuing the open
  /// session (the first call opens one and calls onStart()). Throws std::logic_error while the
  /// loop thread exists.
  void runCycles(std::uint64_t n);
  /// The end of a runCycles() session in steps: runs at most n cycles of the wind-down stop()
  /// would run (ControlLoopOptions::wind_down_s); true once it is over, so that a caller can drain
  /// the telemetry rings between steps. Throws std::logic_error while the loop thread exists.
  bool windDown(std::uint64_t n);
  /// runCycles(round(seconds * rate_hz)).
  void runFor(double seconds);

  /// Latches the e-stop flag; the next cycle to start reads it first and passes it on.
  void requestEmergencyStop() noexcept;
  void clearEmergencyStop() noexcept;
  [[nodiscard]] bool emergencyStopRequested() const noexcept;

  /// Queues a command for the handler; false if the queue is full (the command is dropped and
  /// counted). Callers on any non-real-time threads are serialised by a mutex the cycle never
  /// touches. May block briefly on that mutex; never call it from a cycle handler.
  bool postCommand(const LoopCommand& command);

  /// The ring of one consumer; only that consumer may pop from it.
  [[nodiscard]] SpscRing<TelemetrySample>& telemetry(TelemetryChannel channel) noexcept;
  [[nodiscard]] LoopStatus status() const;
  [[nodiscard]] std::uint64_t cycles() const noexcept;
  /// The thread exists and has not reached max_cycles.
  [[nodiscard]] bool running() const noexcept;
  /// The thread reached max_cycles (it still needs stop() to be joined).
  [[nodiscard]] bool finished() const noexcept;
  [[nodiscard]] const ControlLoopOptions& options() const noexcept { return options_; }
  [[nodiscard]] std::int64_t periodNs() const noexcept { return period_ns_; }

 private:
  /// Timing of one cycle as the clock mode sees it [ns].
  struct CycleTiming {
    std::int64_t deadline_ns = 0;      ///< the deadline the cycle is released for, loop clock
    std::int64_t start_ns = 0;         ///< CLOCK_MONOTONIC when the cycle began
    std::int64_t wake_latency_ns = 0;  ///< start minus deadline; 0 on the simulated clock
    bool deadline_enforced = false;    ///< realtime: check the end against the next deadline
  };

  void threadMain() noexcept;
  void applyRealtimeSetup() noexcept;
  void releaseRealtimeSetup() noexcept;
  void beginSession(bool simulated_clock) noexcept;
  void endSession() noexcept;
  void runRealtimeCycles() noexcept;
  void runSimulatedCycles(std::uint64_t n, bool on_loop_thread) noexcept;
  [[nodiscard]] bool shouldContinue() noexcept;
  bool windDownOnce(std::uint64_t n) noexcept;
  [[nodiscard]] bool ending() const noexcept;
  /// One cycle; returns the deadline of the next one on the loop clock.
  std::int64_t runCycle(const CycleTiming& timing) noexcept;
  /// Completes the sample, pushes it to both rings, updates the counters and histograms.
  void publishCycle(const CycleTiming& timing, std::int64_t compute_ns,
                    std::int64_t missed) noexcept;

  Plant& plant_;
  CycleHandler& handler_;
  const ControlLoopOptions options_;
  const std::int64_t period_ns_;
  const CommandFrame passive_frame_;

  SpscRing<TelemetrySample> ui_ring_;
  SpscRing<TelemetrySample> recorder_ring_;
  SpscRing<LoopCommand> command_queue_;
  std::mutex post_mutex_;  // serialises postCommand() callers; never taken by the cycle

  std::atomic<bool> emergency_stop_{false};
  std::atomic<bool> stop_requested_{false};
  std::atomic<bool> thread_ready_{false};
  LoopStatusBoard board_;

  // Owner thread only.
  std::thread thread_;
  bool session_open_ = false;

  // The cycle's working state: the loop thread's, or the runCycles() caller's. The sample doubles
  // as the cycle's sensor and command buffers, so publishing it copies nothing twice.
  TelemetrySample sample_;
  std::uint64_t cycle_index_ = 0;
  std::uint64_t wind_down_cycles_ = 0;  // the budget, from wind_down_s
  std::uint64_t wind_down_left_ = 0;
  bool winding_down_ = false;
  std::int64_t sim_time_ns_ = 0;
  std::int64_t origin_ns_ = 0;
  ExchangeStatus last_write_status_ = ExchangeStatus::kOk;
};

}  // namespace hybridarm::core
