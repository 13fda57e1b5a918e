#pragma once
/// One session's record in the database: it begins the session, runs the store's Recorder on the
/// loop's recorder ring, logs events, parameter changes and faults (with the black box once it
/// has frozen), and ends the session. A failed write never stops the therapy: the store's
/// sentence is kept in lastError() for the UI and the CLI, and the session carries on.
/// Used by core/session's TherapySession for the GUI and `hybridarm-cli run --db` alike.
/// Thread: any non-real-time threads (the session's owner logs events and parameter changes, its
/// event pump supervisor events and the black box); calls are serialised by a mutex of its own,
/// never shared with the control loop. The Recorder runs its own thread. begin() throws
/// StoreError; nothing else throws beyond std::bad_alloc.

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/safety/black_box.h"
#include "core/safety/supervisor_status.h"
#include "core/store/recorder.h"
#include "core/store/session_store.h"

namespace hybridarm::core {

class SessionRecording {
 public:
  /// Begins the session in `store` and starts recording `ring` (before the loop starts).
  static std::unique_ptr<SessionRecording> begin(SessionStore& store, const SessionInfo& info,
                                                 SpscRing<TelemetrySample>& ring);
  SessionRecording(const SessionRecording&) = delete;
  SessionRecording& operator=(const SessionRecording&) = delete;
  /// Stops the recorder; ends the session as stopped if finish() was not called.
  ~SessionRecording();

  [[nodiscard]] std::int64_t sessionId() const noexcept { return session_id_; }
  [[nodiscard]] RecorderStatus recorderStatus() const { return recorder_->status(); }
  [[nodiscard]] std::string lastError() const;
  [[nodiscard]] std::uint64_t writeFailures() const;

  void logEvent(const SessionEvent& event);
  void logParameterChanges(std::span<const ParameterChange> changes);
  /// Records a supervisor event at loop time `t_ns`: a fault (with its black box, below), limit
  /// engagements (one event per limit), state changes and refused requests (as notes).
  void supervisorEvent(const SupervisorEvent& event, std::int64_t t_ns);
  /// A fault latched: logged with the black box as soon as pollBlackBox() finds it frozen.
  void faultLatched(const SessionEvent& event);
  /// Logs a pending fault once `box` has frozen, then hands the box back to the loop.
  void pollBlackBox(BlackBox& box);

  /// Drains the recorder and ends the session; a pending fault is logged with what the box holds.
  void finish(EndReason reason, std::int64_t ended_unix_ns, BlackBox* box);

 private:
  SessionRecording(SessionStore& store, std::int64_t session_id, SpscRing<TelemetrySample>& ring);
  // The *Locked functions expect mutex_ held.
  void failedLocked(const std::exception& e);
  void logEventLocked(const SessionEvent& event);
  void pollBlackBoxLocked(BlackBox& box);
  void logPendingFaultLocked(const std::vector<TelemetrySample>& samples);

  mutable std::mutex mutex_;

  SessionStore& store_;
  std::int64_t session_id_;
  std::unique_ptr<Recorder> recorder_;
  std::optional<SessionEvent> pending_fault_;
  std::vector<BlackBoxRecord> box_copy_;
  bool finished_ = false;
  std::string last_error_;
  std::uint64_t failures_ = 0;
};

/// The session events a supervisor event becomes (none for the ones not recorded).
[[nodiscard]] std::vector<SessionEvent> sessionEventsFor(const SupervisorEvent& event,
                                                         std::int64_t t_ns);

/// Wall-clock now as the store takes it [ns since 1970, UTC].
[[nodiscard]] std::int64_t unixNowNs();

}  // namespace hybridarm::core
