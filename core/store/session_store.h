#pragma once
/// The session database as the app writes it: patients, the life of a session (begin, events,
/// parameter changes, a fault's black box, end), and the recovery of sessions a crash left open.
/// A Recorder writes the samples through it. Opening takes the writer lock, creates (0600),
/// validates and migrates the file (database_open.h): one SessionStore per file at a time.
/// Usage: open(path); createPatient or findPatient; beginSession(info) -> id; Recorder(store, id,
/// ring).start(); logEvent/logParameterChange/logFault meanwhile; Recorder::stop(); endSession.
/// At start-up the app calls recoverCrashedSessions().
/// Thread: every method may be called from any thread; calls are serialised by a mutex shared
/// with the recorders' threads and never with the control loop. Each call is one transaction.
/// Throws StoreError: kNotFound for an unknown patient or session, kInvalidArgument for a value
/// the store refuses (with the field named), kConflict for a duplicate patient code or a session
/// already ended or still recording, kDiskFull/kIo/kReadOnly when the write fails.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <span>
#include <string_view>
#include <vector>

#include "core/rt/telemetry_sample.h"
#include "core/store/channels.h"
#include "core/store/database_open.h"
#include "core/store/sqlite_db.h"
#include "core/store/store_types.h"

namespace hybridarm::core {

class SessionStore {
 public:
  /// Opens or creates the database at `path` for writing (options.mode is ignored).
  static std::unique_ptr<SessionStore> open(const std::filesystem::path& path,
                                            OpenOptions options = {});

  SessionStore(const SessionStore&) = delete;
  SessionStore& operator=(const SessionStore&) = delete;
  ~SessionStore();

  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }
  /// The file did not exist and was created by open().
  [[nodiscard]] bool created() const noexcept { return created_; }

  std::int64_t createPatient(const PatientInfo& info);
  [[nodiscard]] std::optional<Patient> findPatient(std::string_view code);

  /// Opens a session and records its channel layout; the software version is this build's.
  std::int64_t beginSession(const SessionInfo& info);
  /// Closes a session. Its recorder must be stopped first. kCrashed is the recovery's own.
  void endSession(std::int64_t session_id, EndReason reason, std::int64_t ended_unix_ns);
  /// Marks a session's recording as incomplete; the first reason given is kept.
  void markIncomplete(std::int64_t session_id, std::string_view reason);

  std::int64_t logEvent(std::int64_t session_id, const SessionEvent& event);
  /// A fault event and its black box (the last samples before it, any number) in one transaction.
  std::int64_t logFault(std::int64_t session_id, const SessionEvent& event,
                        std::span<const TelemetrySample> black_box);
  std::int64_t logParameterChange(std::int64_t session_id, const ParameterChange& change);

  /// Stores a calibration of the patient's arm (calibration.id is ignored) and returns its id.
  /// kNotFound for an unknown patient or session, kInvalidArgument for a session of another
  /// patient, a model value out of range (the field named) or a result_json that is not JSON.
  std::int64_t saveArmCalibration(const ArmCalibration& calibration);
  /// The patient's latest calibration (by creation time, then id), if any.
  [[nodiscard]] std::optional<ArmCalibration> latestArmCalibration(std::int64_t patient_id);

  /// Closes every session left open by an earlier run as kCrashed, keeps its committed samples,
  /// sets samples_written from them and the end time to the start plus the last sample's time.
  /// Sessions this process is recording are left alone. Returns the ids closed.
  std::vector<std::int64_t> recoverCrashedSessions();

  /// The session's channels, bound to this build's TelemetrySample layout.
  [[nodiscard]] std::vector<SessionChannel> sessionChannels(std::int64_t session_id);

  /// For the store's own writers (the Recorder): runs f(db) under the store's mutex.
  template <typename F>
  decltype(auto) withDatabase(F&& f) {
    std::lock_guard lock(mutex_);
    return f(db_);
  }

  /// The Recorder registers its session while it runs: endSession and recovery refuse it.
  /// Throws kConflict when the session is already being recorded, kNotFound when it is unknown.
  void beginRecording(std::int64_t session_id);
  void endRecording(std::int64_t session_id) noexcept;

 private:
  SessionStore(OpenedDatabase opened, std::filesystem::path path);
  void requireSession(sqlite::Database& db, std::int64_t session_id) const;

  std::filesystem::path path_;
  bool created_ = false;
  std::mutex mutex_;
  WriterLock lock_;  // declared before db_: released only after the connection is closed
  sqlite::Database db_;
  std::set<std::int64_t> recording_;
};

}  // namespace hybridarm::core
