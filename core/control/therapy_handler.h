#pragma once
/// The cycle handler of a therapy session: per cycle the state estimator and the hybrid
/// controller compute the joint's command, the safety supervisor has the last word on it, and the
/// black box keeps the last seconds. Commands arrive as LoopCommands (TherapyCommand codes);
/// configurations through a lock-free mailbox; supervisor events leave through a lock-free ring.
/// Thread: onStart/onCommand/onCycle/onStop on the loop's thread (real-time safe, no allocation,
/// no lock, no throw); submitConfig(), events() consumer side and blackBox() consumer side from
/// one non-real-time thread (the session facade). The constructor throws std::invalid_argument.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "core/control/hybrid_controller.h"
#include "core/rt/cycle_handler.h"
#include "core/rt/spsc_ring.h"
#include "core/safety/black_box.h"
#include "core/safety/safety_supervisor.h"

namespace hybridarm::core {

/// LoopCommand::code values the therapy handler understands.
enum class TherapyCommand : std::uint32_t {
  kNone = 0,
  kStart = 1,        ///< arm when needed, then start driving
  kStop = 2,         ///< stop driving: motor torque ramps to zero, pressures held
  kReset = 3,        ///< acknowledge a fault (accepted once its cause has cleared)
  kApplyConfig = 4,  ///< take the next configuration from the mailbox
  kDisarm = 5,       ///< Ready -> Disabled: the bundles vent slowly
};

[[nodiscard]] inline LoopCommand therapyCommand(TherapyCommand c) {
  LoopCommand cmd;
  cmd.code = static_cast<std::uint32_t>(c);
  return cmd;
}

struct TherapyHandlerOptions {
  std::size_t joint_index = 0;          ///< which plant joint the controller drives
  bool start_on_session_start = false;  ///< behave as if kStart arrived before the first cycle
  std::size_t event_capacity = 1024;
  double arm_retry_s = 0.05;  ///< pause between arm attempts while the sensors settle
};

class TherapyHandler final : public CycleHandler {
 public:
  TherapyHandler(const DeviceProfile& profile, const ControllerConfig& initial,
                 const SafetyLimits& limits, double period_s,
                 const TherapyHandlerOptions& options = {}, const ControllerTuning& tuning = {});

  // Non-real-time side (one thread).
  /// Checks a configuration against the joint; the reason when it cannot be applied.
  [[nodiscard]] std::optional<std::string> checkConfig(const ControllerConfig& config) const;
  /// Checks and queues it; the caller then posts therapyCommand(kApplyConfig). Returns the reason
  /// it was refused (invalid, or the mailbox full), nullopt when queued.
  std::optional<std::string> submitConfig(const ControllerConfig& config);
  [[nodiscard]] SpscRing<SupervisorEvent>& events() noexcept { return events_; }
  /// The operator's screen took telemetry (ControlFacade::drainTelemetry()). The first call arms
  /// the lease; then, while the device drives, no renewal seen for longer than
  /// SafetyLimits::watchdog.operator_lease_s of loop time is a fault (0: no lease). The control
  /// cycle notes the loop time at which it sees the count change, so a backlog in the telemetry
  /// queue does not age a renewal. Any thread; one atomic increment.
  void renewOperatorLease() noexcept { lease_renewals_.fetch_add(1, std::memory_order_release); }
  [[nodiscard]] BlackBox& blackBox() noexcept { return black_box_; }
  [[nodiscard]] const JointProfile& joint() const noexcept { return joint_; }

  // CycleHandler (real-time thread).
  void onStart(const LoopStartInfo& info) noexcept override;
  void onCommand(const LoopCommand& command) noexcept override;
  void onCycle(const CycleInput& in, CommandFrame& out,
               ControllerOutputs& outputs) noexcept override;
  /// The session ends: a Running device is stopped by the supervisor's stop (brake, ramp,
  /// hold); ready once it holds (Ready, Disabled, or a fault past its ramp).
  bool readyToEnd() noexcept override;
  void onStop() noexcept override;

  /// The supervisor, for status reads on the loop's thread (tests on the simulated clock).
  [[nodiscard]] const SafetySupervisor& supervisor() const noexcept { return supervisor_; }
  [[nodiscard]] const HybridController& controller() const noexcept { return controller_; }

 private:
  void checkOperatorLease(std::int64_t loop_time_ns) noexcept;
  void pursueRunIntent(std::uint64_t cycle) noexcept;
  void passiveOutputs(const JointSensors& s, JointControllerOutputs& o) const noexcept;
  void drive(const JointSensors& sensors, JointCommand& out,
             JointControllerOutputs& outputs) noexcept;
  void publish(const CycleInput& in, const CommandFrame& out,
               const ControllerOutputs& outputs) noexcept;

  JointProfile joint_;
  TherapyHandlerOptions options_;
  HybridController controller_;
  SafetySupervisor supervisor_;
  BlackBox black_box_;
  SpscRing<ControllerConfig> mailbox_;
  SpscRing<SupervisorEvent> events_;
  std::atomic<std::uint64_t> lease_renewals_{0};  // 0: no operator screen has taken telemetry
  std::uint64_t lease_seen_renewals_ = 0;         // control thread only
  std::int64_t lease_seen_ns_ = 0;                // loop time it saw the last renewal
  std::int64_t lease_ns_ = 0;
  bool run_intent_ = false;
  bool driving_ = false;
  std::uint64_t next_arm_cycle_ = 0;
  std::uint64_t arm_retry_cycles_ = 1;
  std::uint64_t settle_wait_cycles_ = 0;  // waited for the sensors to settle before arming
  std::uint64_t last_event_sequence_ = 0;
  TelemetrySample record_;
};

}  // namespace hybridarm::core
