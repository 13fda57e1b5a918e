#pragma once
/// The one door from the application (GUI, CLI) to a running therapy loop: commands in,
/// telemetry and status out. It owns the ControlLoop around a plant and a TherapyHandler. The
/// supervisor's events leave through the session that owns the facade (core/session: its event
/// pump is the event ring's one consumer).
/// Thread: every method from one non-real-time thread (the GUI thread), except emergencyStop(),
/// which any thread may call (it sets the loop's atomic flag that the cycle reads first).
/// Nothing here touches the real-time thread's state directly. Throws what ControlLoop throws
/// (std::invalid_argument for bad options, std::system_error if the thread cannot start).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "core/control/therapy_handler.h"
#include "core/rt/control_loop.h"
#include "core/rt/headless_run.h"

namespace hybridarm::core {

/// What the application shows of the loop: the latest cycle's supervisor report and the loop's
/// own counters.
struct FacadeStatus {
  bool loop_running = false;
  LoopStatus loop;           ///< cycles, overruns, latency, real-time grants, drops
  bool have_sample = false;  ///< at least one telemetry sample arrived
  SupervisorState supervisor_state = SupervisorState::kDisabled;
  FaultCode fault = FaultCode::kNone;
  std::uint32_t active_limits = 0;
  bool emergency_stop_latched = false;
  std::uint64_t last_cycle = 0;
};

class ControlFacade {
 public:
  ControlFacade(Plant& plant, TherapyHandler& handler, const ControlLoopOptions& options = {});
  ControlFacade(const ControlFacade&) = delete;
  ControlFacade& operator=(const ControlFacade&) = delete;
  ~ControlFacade();

  /// Starts the loop thread: the drives stay disabled until startTherapy().
  void startLoop();
  /// Stops the loop thread (the handler's safe passive frame is the last command sent).
  void stopLoop() noexcept;
  /// A headless session: runs the loop on its own clock for its max_cycles in the caller's thread
  /// (core/rt/headless_run.h), the hooks draining the UI telemetry; then stops it. Not while the
  /// loop's thread runs.
  HeadlessRunSummary runHeadless(const HeadlessRunHooks& hooks);
  [[nodiscard]] bool loopRunning() const noexcept { return loop_.running(); }

  /// Arms the supervisor if needed and starts driving. False if the command queue is full.
  bool startTherapy();
  /// Motor torque ramps to zero, pressures held (the supervisor's Stopping -> Ready).
  bool stopTherapy();
  /// Acknowledges a fault; releases a latched emergency stop first. Accepted by the supervisor
  /// only once the fault's cause has cleared.
  bool resetFault();
  /// Any thread, any time: the next cycle reads it first and the supervisor enters its fault.
  void emergencyStop() noexcept { loop_.requestEmergencyStop(); }

  /// Checks and queues new settings; they blend in bumplessly. The reason if refused.
  std::optional<std::string> applyConfig(const ControllerConfig& config);
  /// Checks settings without applying them (for the UI's fields).
  [[nodiscard]] std::optional<std::string> checkConfig(const ControllerConfig& config) const;
  [[nodiscard]] const ControllerConfig& lastAppliedConfig() const noexcept { return last_config_; }

  /// Moves the newest telemetry into `out` (oldest first); returns how many. Renews the
  /// operator's lease (TherapyHandler::renewOperatorLease): the screen that drains is alive.
  std::size_t drainTelemetry(std::span<TelemetrySample> out) noexcept;
  [[nodiscard]] FacadeStatus status() const;

  /// The recorder's ring (core/store attaches its recorder thread to it).
  [[nodiscard]] SpscRing<TelemetrySample>& recorderRing() noexcept {
    return loop_.telemetry(TelemetryChannel::kRecorder);
  }
  /// The handler's black box, frozen after a fault (consumer side).
  [[nodiscard]] BlackBox& blackBox() noexcept { return handler_.blackBox(); }
  [[nodiscard]] const JointProfile& joint() const noexcept { return handler_.joint(); }
  [[nodiscard]] double periodSeconds() const noexcept { return period_s_; }

 private:
  bool post(TherapyCommand c);

  TherapyHandler& handler_;
  ControlLoop loop_;
  double period_s_;
  ControllerConfig last_config_;
  TelemetrySample last_sample_{};
  bool have_sample_ = false;
};

}  // namespace hybridarm::core
