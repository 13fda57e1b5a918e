#pragma once
/// A patient's progress: one row per recorded session of the patient, oldest first, with the
/// figures a clinician follows over a course of therapy (date, mode, duration, range of motion,
/// interaction torque Qh, how much of the motion the device drove, the assistance settings and
/// the faults). Every figure is the session's summary figure (computeSessionFigures,
/// docs/control.md "Summary figures"), so a row reads as `sessions show` and the review read the
/// session. What `hybridarm-cli sessions progress` prints and the GUI's Progress view shows.
/// Units: s, rad, N m, N m/rad, N m s/rad, J; shares fractions. Thread: the caller's, with its
/// own SessionReview. Throws StoreError: kNotFound for an unknown patient code, and what
/// SessionReview throws.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/store/session_figures.h"
#include "core/store/store_types.h"

namespace hybridarm::core {

class SessionReview;

/// The controller's assistance settings as the record holds them (nullopt: not recorded, e.g.
/// the passive drives). Kd and Bd: the impedance (4) toward the target; the resistance (9).
struct AssistanceSettings {
  std::optional<double> stiffness_nm_per_rad;        ///< Kd
  std::optional<double> damping_nms_per_rad;         ///< Bd
  std::optional<double> resist_viscous_nms_per_rad;  ///< Qr's viscous part
  std::optional<double> resist_constant_nm;          ///< Qr's constant part
  friend bool operator==(const AssistanceSettings&, const AssistanceSettings&) = default;
};

struct ProgressRow {
  std::int64_t session_id = 0;
  std::int64_t started_unix_ns = 0;
  std::string mode;  ///< the start mode, as recorded ("robot_in_charge")
  std::optional<EndReason> end_reason;
  StoredSessionFigures figures{};          ///< duration, range, Qh, device work share, faults
  AssistanceSettings settings_at_start{};  ///< from the session's parameters
  AssistanceSettings settings_at_end{};    ///< after the parameter changes during the session
  int setting_changes = 0;                 ///< parameter changes of the settings above

  [[nodiscard]] double rangeOfMotionRad() const noexcept {
    return figures.figures.q_max_rad - figures.figures.q_min_rad;
  }
};

/// One row per session of the patient with `patient_code`, oldest first (none: an empty list).
[[nodiscard]] std::vector<ProgressRow> patientProgress(SessionReview& review,
                                                       std::string_view patient_code);

/// The columns of a progress row that a trend can follow, in the order of the table.
enum class ProgressColumn : std::uint8_t {
  kDuration,
  kRangeOfMotion,
  kPeakQh,
  kRmsQh,
  kDeviceWorkShare,
  kStiffness,
  kDamping,
  kFaults,
  kEmergencyStops,
};
inline constexpr int kProgressColumnCount = 9;

/// The column's name, with its display unit ("range of motion [deg]").
[[nodiscard]] std::string_view progressColumnName(ProgressColumn c) noexcept;
/// The column's value in its display unit (deg, %, s, N m, counts); NaN where the row has none.
[[nodiscard]] double progressValue(const ProgressRow& row, ProgressColumn c) noexcept;

}  // namespace hybridarm::core
