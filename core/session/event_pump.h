#pragma once
/// The session's supervisor events leave the real-time thread through the handler's event ring;
/// the pump takes them from there on a thread of its own (never the GUI thread): it records each
/// one (SessionRecording::supervisorEvent, at loop time cycle x period), logs a fault with its
/// black box once the box has frozen, keeps the session's event summary, and keeps a bounded
/// queue of the events for a user interface to take. It is the ring's and the box's only
/// consumer while it runs.
/// Thread: start(), stop(), flush() from the session's owner; take() and summary() from any
/// thread. No throw from the pump thread (a failed write is kept in the recording's lastError()).

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <span>
#include <string>
#include <thread>

#include "core/rt/spsc_ring.h"
#include "core/safety/black_box.h"
#include "core/safety/supervisor_status.h"

namespace hybridarm::core {

class SessionRecording;

/// What the supervisor reported over a session.
struct SessionEventSummary {
  std::uint64_t events = 0;
  std::uint64_t faults = 0;
  std::string first_fault;  ///< technical name and clinician's sentence of the first fault
  SupervisorState state = SupervisorState::kDisabled;  ///< after the last state change seen
  std::uint64_t forwarded_dropped = 0;  ///< events no one took from the UI queue in time
};

class SessionEventPump {
 public:
  /// `events` and `box` are null for a session without a supervisor (passive drives), `recording`
  /// when the session is not recorded. `forward_capacity`: events kept for take().
  SessionEventPump(SpscRing<SupervisorEvent>* events, BlackBox* box, SessionRecording* recording,
                   double period_s, std::size_t forward_capacity = 4096);
  SessionEventPump(const SessionEventPump&) = delete;
  SessionEventPump& operator=(const SessionEventPump&) = delete;
  ~SessionEventPump();

  void start();
  /// Takes what is left, then stops the thread. Idempotent.
  void stop() noexcept;
  /// Returns once everything queued in the ring at the call has been taken (a headless run on the
  /// simulated clock calls it between chunks of cycles); drains in the caller's thread when the
  /// pump is not running.
  void flush();

  /// Moves the oldest forwarded events into `out`; returns how many.
  std::size_t take(std::span<SupervisorEvent> out);
  [[nodiscard]] SessionEventSummary summary() const;

 private:
  void threadMain() noexcept;
  void drainOnce() noexcept;
  void handle(const SupervisorEvent& e);

  SpscRing<SupervisorEvent>* events_;
  BlackBox* box_;
  SessionRecording* recording_;
  double period_s_;
  std::size_t forward_capacity_;

  mutable std::mutex mutex_;  // summary_, forwarded_, flush counters, stop_; never the loop's
  std::condition_variable wake_;
  std::condition_variable flushed_cv_;
  SessionEventSummary summary_;
  std::deque<SupervisorEvent> forwarded_;
  std::uint64_t flush_requested_ = 0;
  std::uint64_t flush_done_ = 0;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace hybridarm::core
