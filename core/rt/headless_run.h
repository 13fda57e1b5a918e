#pragma once
/// A headless session for `hybridarm-cli run` and batch studies: runs a ControlLoop for a given
/// duration, consumes its UI telemetry ring in the caller's thread and sums the run up.
/// Realtime: the loop runs on its own thread at its rate while the caller drains the ring.
/// Simulated: the loop runs synchronously on the simulated clock, as fast as it goes, in chunks
/// the ring can hold, so no sample is dropped.
/// Units: SI (rad, N m), times ns; the CLI converts to degrees. Thread: runHeadless() blocks the
/// caller for the run; `cancel` may be set from any thread or a signal handler. Not real-time
/// code itself. Throws what ControlLoop's constructor, start() and runCycles() throw, and
/// std::invalid_argument for a negative or non-finite duration.

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>

#include "core/plant/plant.h"
#include "core/rt/control_loop.h"
#include "core/rt/cycle_handler.h"
#include "core/rt/telemetry_sample.h"

namespace hybridarm::core {

/// What a headless run does besides running: the caller's callbacks and waits.
struct HeadlessRunHooks {
  const std::atomic<bool>* cancel = nullptr;  ///< when it reads true, the run ends early
  /// Called in the caller's thread for every UI telemetry sample, in order (e.g. run figures).
  std::function<void(const TelemetrySample&)> on_sample;
  /// Called with the loop before its first cycle and after it has stopped (e.g. to start and
  /// stop a recorder on the loop's recorder ring).
  std::function<void(ControlLoop&)> before_start;
  std::function<void(ControlLoop&)> after_stop;
  /// Simulated clock only: before each chunk of cycles, wait until the recorder ring has room
  /// for the whole chunk. Set it when a recorder drains that ring: a headless run outpaces any
  /// recorder (200 000 cycles/s), and nothing is gained by running ahead of it and dropping.
  /// The real-time loop never waits: there a slow recorder drops and says so.
  bool wait_for_recorder = false;
  /// Simulated clock only: called before each chunk of cycles (e.g. to let the thread that takes
  /// the supervisor's events catch up, for the same reason).
  std::function<void()> between_chunks;
};

struct HeadlessRunOptions : HeadlessRunHooks {
  double duration_s = 10.0;
  bool realtime = false;    ///< true: wall-clock 1 kHz thread; false: simulated clock
  ControlLoopOptions loop;  ///< rate, priority, memory lock; clock and max_cycles are set here
};

/// Extremes reached by one joint over the run, from the telemetry samples.
struct JointRunFigures {
  double peak_abs_motor_torque_command_nm = 0.0;  ///< max |CommandFrame motor_torque_nm|
  double peak_abs_motor_torque_actual_nm = 0.0;   ///< max |sensors motor_torque_actual_nm|
  bool truth_seen = false;                        ///< some sample had truth_valid
  double peak_abs_qh_truth_nm = 0.0;              ///< max |truth interaction_torque_nm| (Qh)
  bool angle_seen = false;                        ///< q_min_rad/q_max_rad are valid
  double q_min_rad = 0.0;                         ///< measured angle range reached
  double q_max_rad = 0.0;
};

/// What a run's telemetry says. add() takes samples in any order.
struct TelemetryFigures {
  std::uint64_t samples = 0;
  std::uint64_t emergency_stop_cycles = 0;  ///< samples whose cycle saw the e-stop flag
  std::uint64_t read_not_ok = 0;            ///< read_status other than kOk
  std::uint64_t write_not_ok = 0;           ///< write_status other than kOk
  std::size_t joint_count = 0;
  std::array<JointRunFigures, kMaxJoints> joints{};

  void add(const TelemetrySample& sample) noexcept;
};

struct HeadlessRunSummary {
  bool realtime = false;
  bool cancelled = false;
  double loop_time_s = 0.0;    ///< cycles x period: the span of loop time covered
  LoopStatus loop;             ///< final status: cycles, overruns, latency, RT grants, drops
  TelemetryFigures telemetry;  ///< from the UI ring; loop.telemetry_dropped[kUi] were lost
};

HeadlessRunSummary runHeadless(Plant& plant, CycleHandler& handler,
                               const HeadlessRunOptions& options);

/// The same on a loop built by the caller: its clock and rate as constructed, for its
/// options().max_cycles cycles (which must be > 0). Throws std::invalid_argument for
/// max_cycles 0, and what start() and runCycles() throw.
HeadlessRunSummary runLoopHeadless(ControlLoop& loop, const HeadlessRunHooks& hooks);

}  // namespace hybridarm::core
