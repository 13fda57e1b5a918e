#pragma once
/// The always-on black box: a preallocated ring of the last cycles at full rate, each the loop's
/// TelemetrySample with the supervisor's status of that cycle. When a fault latches (an event
/// kFaultLatched in the recorded status, or trigger()) it records post_trigger_s more, then
/// freezes: it stops overwriting and offers its content to a non-real-time consumer, which copies
/// it out (for the recorder, with the fault) and releases it; recording then starts afresh.
/// Handshake: one atomic phase, Recording -> Triggered -> Frozen written by the real-time side
/// only, Frozen -> Recording by the consumer only; the ring is touched by the real-time side while
/// not Frozen and by the consumer only while Frozen (release/acquire on the phase).
/// Units s; cycles. Thread: record() and trigger() on the real-time thread only, noexcept,
/// allocation- and lock-free (a record copies one slot); frozen(), trigger info and dropped() from
/// any thread; copyOut() and release() on one consumer thread (copyOut() allocates). The
/// constructor throws std::invalid_argument for a bad period or duration, std::bad_alloc on OOM.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "core/rt/telemetry_sample.h"
#include "core/safety/supervisor_status.h"

namespace hybridarm::core {

struct BlackBoxRecord {
  TelemetrySample telemetry;
  SupervisorStatus supervisor;
};

static_assert(std::is_trivially_copyable_v<BlackBoxRecord>);

/// What froze the black box.
struct BlackBoxTrigger {
  std::uint64_t cycle = 0;  ///< CycleInput::cycle of the cycle that latched the fault
  FaultCode fault = FaultCode::kNone;
};

class BlackBox {
 public:
  /// Holds pre_trigger_s + post_trigger_s of cycles at period_s (rounded up).
  explicit BlackBox(double period_s, double pre_trigger_s = 2.0, double post_trigger_s = 0.5);
  BlackBox(const BlackBox&) = delete;
  BlackBox& operator=(const BlackBox&) = delete;

  /// Real-time side, once per cycle after SafetySupervisor::apply(). Dropped while frozen.
  void record(const TelemetrySample& sample, const SupervisorStatus& status) noexcept;
  /// Real-time side: the next record() becomes the trigger's sample, as if its fault had latched;
  /// the box freezes after the post-trigger time. No effect unless recording. Not needed for
  /// supervisor faults: record() sees their kFaultLatched event itself.
  void trigger(FaultCode fault, std::uint64_t cycle) noexcept;

  /// True once the content is complete and stable. Any thread.
  [[nodiscard]] bool frozen() const noexcept;
  /// Consumer: the content, oldest first, into `out` (replaced); false and `out` untouched when
  /// not frozen. `trigger`, if not null, gets what froze it.
  bool copyOut(std::vector<BlackBoxRecord>& out, BlackBoxTrigger* trigger = nullptr) const;
  /// Consumer: hands the ring back to the real-time side, empty. No effect unless frozen.
  void release() noexcept;

  [[nodiscard]] std::size_t capacity() const noexcept { return slots_.size(); }
  [[nodiscard]] std::size_t postTriggerCycles() const noexcept { return post_cycles_; }
  /// Records refused while frozen, since construction.
  [[nodiscard]] std::uint64_t dropped() const noexcept {
    return dropped_.load(std::memory_order_relaxed);
  }

 private:
  enum class Phase : std::uint8_t { kRecording, kTriggered, kFrozen };

  std::vector<BlackBoxRecord> slots_;
  std::size_t post_cycles_;
  std::atomic<Phase> phase_{Phase::kRecording};
  std::atomic<std::uint64_t> dropped_{0};
  // Owned by the real-time side except while frozen (see the handshake above).
  std::uint64_t head_ = 0;
  std::size_t post_left_ = 0;
  BlackBoxTrigger trigger_;
};

}  // namespace hybridarm::core
