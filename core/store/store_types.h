#pragma once
/// The records of the session store: patients, sessions, events, parameter changes, and the
/// filters of the review API. Plain values. Times: `*_unix_ns` are wall-clock instants the app
/// supplies (ns since 1970, UTC; core reads no wall clock); `t_ns` is the control loop's clock
/// (TelemetrySample::loop_time_ns, ns since the session's first cycle), so events line up with
/// samples. Text names (toString/parse*) are the values stored in the database.
/// Thread: values, no sharing. No throw beyond std::bad_alloc.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hybridarm::core {

enum class AffectedSide { kLeft, kRight, kBoth, kUnknown };

/// Why a session ended. kCrashed is set by recoverCrashedSessions(), never by the app.
enum class EndReason { kCompleted, kStopped, kFault, kCrashed };

enum class EventKind { kModeSwitch, kLimitHit, kFault, kEmergencyStop, kNote };

/// Who made an event or a parameter change; a person's name goes into `actor_name`.
enum class Actor { kTherapist, kSupervisor, kController, kSystem };

[[nodiscard]] std::string_view toString(AffectedSide side) noexcept;
[[nodiscard]] std::string_view toString(EndReason reason) noexcept;
[[nodiscard]] std::string_view toString(EventKind kind) noexcept;
[[nodiscard]] std::string_view toString(Actor actor) noexcept;
[[nodiscard]] std::optional<AffectedSide> parseAffectedSide(std::string_view text) noexcept;
[[nodiscard]] std::optional<EndReason> parseEndReason(std::string_view text) noexcept;
[[nodiscard]] std::optional<EventKind> parseEventKind(std::string_view text) noexcept;
[[nodiscard]] std::optional<Actor> parseActor(std::string_view text) noexcept;

struct PatientInfo {
  std::string code;  ///< pseudonymous code, unique, 1..64 characters; what exports carry
  std::string name;  ///< optional ("" = none); never exported with --pseudonymize
  std::optional<int> birth_year;
  AffectedSide affected_side = AffectedSide::kUnknown;
  std::string notes;  ///< free text, optional; never exported with --pseudonymize
};

struct Patient {
  std::int64_t id = 0;
  PatientInfo info;
};

/// What the app knows when a session begins.
struct SessionInfo {
  std::int64_t patient_id = 0;
  std::string therapist;
  std::int64_t started_unix_ns = 0;
  std::string device_kind;               ///< "sim" or "can"
  std::string device_name;               ///< Plant::name(), e.g. "sim" or "can0"
  std::string profile_name;              ///< DeviceProfile::name
  std::string profile_json = "{}";       ///< the device profile as loaded (JSON text)
  std::string profile_sha256;            ///< SHA-256 of profile_json, 64 hex digits ("" = none)
  std::string parameters_json = "{}";    ///< every controller/supervisor/plant parameter (JSON)
  std::string safety_limits_json;        ///< the supervisor's limits in force (JSON, "" = none)
  std::string mode;                      ///< therapy mode at the start, e.g. "patient_in_charge"
  double rate_hz = 1000.0;               ///< control rate [Hz]
  std::vector<std::string> joint_names;  ///< recorded joints in the plant's order, e.g. {"J2"}
};

struct SessionEvent {
  std::int64_t id = 0;  ///< set when read back
  std::int64_t t_ns = 0;
  EventKind kind = EventKind::kNote;
  std::optional<std::int64_t> code;  ///< fault or limit code
  std::string text;                  ///< fault text, limit name, new mode, or the note itself
  Actor actor = Actor::kSystem;
  std::string actor_name;  ///< optional person's name ("" = none)
};

struct ParameterChange {
  std::int64_t id = 0;  ///< set when read back
  std::int64_t t_ns = 0;
  std::string name;            ///< e.g. "controller.stiffness_nm_per_rad"
  std::string old_value_json;  ///< "" when there was none
  std::string new_value_json;
  Actor actor = Actor::kTherapist;
  std::string actor_name;
};

struct SessionSummary {
  std::int64_t id = 0;
  std::int64_t patient_id = 0;
  std::string patient_code;
  std::string therapist;
  std::int64_t started_unix_ns = 0;
  std::optional<std::int64_t> ended_unix_ns;
  std::string device_kind;
  std::string device_name;
  std::string profile_name;
  std::string mode;
  double rate_hz = 0.0;
  std::string software_version;
  std::optional<EndReason> end_reason;  ///< nullopt while open
  std::string incomplete_reason;        ///< "" when every sample was recorded
  std::int64_t samples_written = 0;     ///< committed samples
  std::int64_t samples_dropped = 0;     ///< lost in the telemetry ring (recorder behind)
  std::int64_t samples_lost = 0;        ///< received but not written (write failure)

  [[nodiscard]] bool isOpen() const noexcept { return !end_reason.has_value(); }
  /// Ended normally (completed, stopped or fault) with every sample recorded.
  [[nodiscard]] bool recordingComplete() const noexcept {
    return end_reason.has_value() && *end_reason != EndReason::kCrashed &&
           incomplete_reason.empty();
  }
};

/// The session's own duration [s]: its cycles (one sample each, written, dropped or lost) times
/// the control period 1 / rate_hz. The loop's clock, never the wall clock: a session on the
/// simulation clock runs its 7 s in a fraction of a second of wall time (#17). 0 without a rate.
/// The one definition the review list and summary, `sessions list` and the exports show.
[[nodiscard]] double sessionDurationS(const SessionSummary& s) noexcept;

struct SessionDetails {
  SessionSummary summary;
  std::string profile_json;
  std::string profile_sha256;  ///< "" for sessions recorded before schema 2
  std::string parameters_json;
  std::string safety_limits_json;  ///< "" for sessions recorded before schema 2
  std::vector<std::string> joint_names;
};

/// Criteria of listSessions(); unset ones match everything.
struct SessionFilter {
  std::optional<std::string> patient_code;
  std::optional<std::int64_t> started_from_unix_ns;  ///< inclusive
  std::optional<std::int64_t> started_to_unix_ns;    ///< inclusive
  std::optional<std::string> mode;  ///< the start mode or any mode switched to during the session
  std::optional<EndReason> end_reason;
  bool open_only = false;
};

/// A span of the loop clock, both ends inclusive [ns].
struct TimeRange {
  std::int64_t from_ns = std::numeric_limits<std::int64_t>::min();
  std::int64_t to_ns = std::numeric_limits<std::int64_t>::max();
  [[nodiscard]] bool contains(std::int64_t t) const noexcept { return t >= from_ns && t <= to_ns; }
};

/// Equal time buckets on the loop clock: bucket b < count covers
/// [from_ns + b * bucket_ns, from_ns + (b + 1) * bucket_ns). A plot asks for one bucket per pixel
/// column of its visible range; `sessions export --decimate N` for N over the session.
struct BucketGrid {
  std::int64_t from_ns = 0;
  double bucket_ns = 1.0;  ///< > 0
  std::size_t count = 1;   ///< >= 1

  /// The `buckets` buckets over [first_ns, last_ns], both ends inside.
  [[nodiscard]] static BucketGrid spanning(std::int64_t first_ns, std::int64_t last_ns,
                                           std::size_t buckets) noexcept;
  /// The last time inside the grid.
  [[nodiscard]] std::int64_t lastNs() const noexcept;
  /// The bucket that holds `t_ns`, or `count` when it lies outside the grid.
  [[nodiscard]] std::size_t indexOf(std::int64_t t_ns) const noexcept;
  /// The first time in bucket b < count (indexOf() of it is b, of the time before it is not).
  [[nodiscard]] std::int64_t firstNs(std::size_t b) const noexcept;
  friend bool operator==(const BucketGrid&, const BucketGrid&) = default;
};

/// The controller's model of one patient's arm (#20): the load of the exoskeleton with the arm
/// (13), (10) and the joint's friction (11), as a calibration identified them
/// (core/analysis/arm_identification.h). The gravity term is the product M rho: the fit cannot
/// part the mass from its centre of mass. Units SI: kg m^2, kg m, N m s/rad, N m.
struct ArmModel {
  double inertia_kgm2 = 0.0;          ///< Jl, > 0
  double mass_com_x_kgm = 0.0;        ///< M rho1
  double mass_com_y_kgm = 0.0;        ///< M rho2
  double viscous_friction_nms = 0.0;  ///< N, >= 0
  double coulomb_friction_nm = 0.0;   ///< Tc, >= 0
  friend bool operator==(const ArmModel&, const ArmModel&) = default;
};

/// One stored calibration of a patient's arm.
struct ArmCalibration {
  std::int64_t id = 0;  ///< 0 until stored
  std::int64_t patient_id = 0;
  std::int64_t session_id = 0;  ///< the session whose recorded motion it was identified from
  std::int64_t created_unix_ns = 0;
  ArmModel model{};
  std::string result_json;  ///< the identification's report: estimates, intervals, residual
};

}  // namespace hybridarm::core
