#pragma once
/// The interface through which the real-time loop asks a controller what to command, once per
/// cycle. Issue 4's controller and supervisor implement it; PassiveHandler is the built-in one.
/// Units: SI as in core/plant/plant.h. Thread: every method is called on the loop's thread (or on
/// the caller's thread of ControlLoop::runCycles), never concurrently. onCommand() and onCycle()
/// run inside the cycle and must be real-time safe: no allocation, no lock, no blocking call,
/// no logging. onStart()/onStop() run on the same thread outside the timed cycles. None may throw.

#include <cstdint>

#include "core/plant/plant.h"
#include "core/rt/loop_command.h"
#include "core/rt/telemetry_sample.h"

namespace hybridarm::core {

/// What the loop tells a handler when a session starts.
struct LoopStartInfo {
  double period_s = 0.0;
  std::size_t joint_count = 0;
  bool simulated_clock = false;
};

/// What the handler sees of one cycle. Valid only during the onCycle() call.
struct CycleInput {
  std::uint64_t cycle = 0;        ///< index since the session started, contiguous
  std::int64_t loop_time_ns = 0;  ///< the deadline this cycle was released for
  double period_s = 0.0;          ///< nominal period; skipped deadlines show in loop_time_ns
  bool emergency_stop = false;    ///< the e-stop flag, read first in this cycle
  ExchangeStatus read_status = ExchangeStatus::kOk;        ///< this cycle's Plant::read()
  ExchangeStatus last_write_status = ExchangeStatus::kOk;  ///< the previous cycle's write()
  const SensorFrame* sensors = nullptr;                    ///< never null inside onCycle()
};

class CycleHandler {
 public:
  CycleHandler() = default;
  CycleHandler(const CycleHandler&) = delete;
  CycleHandler& operator=(const CycleHandler&) = delete;
  virtual ~CycleHandler() = default;

  /// Before the first cycle of a session.
  virtual void onStart(const LoopStartInfo& info) noexcept { static_cast<void>(info); }
  /// A command from the loop's queue; called in the cycle, after the e-stop read and before the
  /// plant is read, at most ControlLoopOptions::max_commands_per_cycle times per cycle.
  virtual void onCommand(const LoopCommand& command) noexcept { static_cast<void>(command); }
  /// Fills `out` for the plant and `outputs` for telemetry. The loop pre-fills `out` with the
  /// safe passive frame (drives disabled, valves closed) and `outputs` with zeros each cycle, so
  /// whatever the handler leaves untouched is safe.
  virtual void onCycle(const CycleInput& in, CommandFrame& out,
                       ControllerOutputs& outputs) noexcept = 0;
  /// The session is ending (ControlLoop::stop(), the loop's max_cycles, #16): called before each
  /// further cycle until it returns true or ControlLoopOptions::wind_down_s has passed. Bring the
  /// device to its safe state (a stop ramp) and return true once the frame last sent is safe
  /// (the drive disabled, the valves holding): it is the last the device gets. The default, for
  /// a handler whose every frame is safe: at once.
  virtual bool readyToEnd() noexcept { return true; }
  /// After the last cycle of a session.
  virtual void onStop() noexcept {}
};

}  // namespace hybridarm::core
