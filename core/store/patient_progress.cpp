#include "core/store/patient_progress.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/model/units.h"
#include "core/store/session_review.h"
#include "core/store/store_error.h"

namespace hybridarm::core {
namespace {

// The record's names of the settings (core/control/controller_config_json.cpp).
constexpr std::array<std::string_view, 4> kSettingNames{
    "controller.stiffness_nm_per_rad", "controller.damping_nms_per_rad",
    "controller.resist.viscous_nms_per_rad", "controller.resist.constant_nm"};

std::optional<double>* settingOf(AssistanceSettings& s, std::size_t i) {
  const std::array<std::optional<double>*, 4> fields{
      &s.stiffness_nm_per_rad, &s.damping_nms_per_rad, &s.resist_viscous_nms_per_rad,
      &s.resist_constant_nm};
  return fields[i];
}

std::optional<double> numberIn(const nlohmann::json& value) {
  if (value.is_number()) return value.get<double>();
  return std::nullopt;
}

// The settings in the session's parameters_json ({"controller": {"controller.<path>": value}}); a
// record without them (a passive drive, an unreadable text) has none.
AssistanceSettings settingsIn(const std::string& parameters_json) {
  AssistanceSettings s;
  const nlohmann::json p = nlohmann::json::parse(parameters_json, nullptr, false);
  if (!p.is_object() || !p.contains("controller") || !p["controller"].is_object()) return s;
  const nlohmann::json& c = p["controller"];
  for (std::size_t i = 0; i < kSettingNames.size(); ++i) {
    const auto it = c.find(std::string(kSettingNames[i]));
    if (it != c.end()) *settingOf(s, i) = numberIn(*it);
  }
  return s;
}

// Applies the session's parameter changes of the settings to `row.settings_at_end`.
void applyChanges(const std::vector<ParameterChange>& changes, ProgressRow& row) {
  for (const ParameterChange& change : changes) {
    const auto named = std::find(kSettingNames.begin(), kSettingNames.end(), change.name);
    if (named == kSettingNames.end()) continue;
    ++row.setting_changes;
    const nlohmann::json v = nlohmann::json::parse(change.new_value_json, nullptr, false);
    *settingOf(row.settings_at_end, static_cast<std::size_t>(named - kSettingNames.begin())) =
        numberIn(v);
  }
}

double orNaN(const std::optional<double>& v) {
  return v ? *v : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

std::vector<ProgressRow> patientProgress(SessionReview& review, std::string_view patient_code) {
  const auto patients = review.patients();
  if (std::none_of(patients.begin(), patients.end(),
                   [&](const Patient& p) { return p.info.code == patient_code; })) {
    throw StoreError(StoreErrorKind::kNotFound,
                     "no patient with the code '" + std::string(patient_code) + "'");
  }
  SessionFilter filter;
  filter.patient_code = std::string(patient_code);
  std::vector<ProgressRow> rows;
  for (const SessionSummary& s : review.listSessions(filter)) {
    ProgressRow row;
    row.session_id = s.id;
    row.started_unix_ns = s.started_unix_ns;
    row.mode = s.mode;
    row.end_reason = s.end_reason;
    row.figures = computeSessionFigures(review, s.id);
    row.settings_at_start = settingsIn(review.session(s.id).parameters_json);
    row.settings_at_end = row.settings_at_start;
    applyChanges(review.parameterChanges(s.id), row);
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string_view progressColumnName(ProgressColumn c) noexcept {
  switch (c) {
    case ProgressColumn::kDuration:
      return "duration [s]";
    case ProgressColumn::kRangeOfMotion:
      return "range of motion [deg]";
    case ProgressColumn::kPeakQh:
      return "peak |Qh| [N m]";
    case ProgressColumn::kRmsQh:
      return "RMS Qh [N m]";
    case ProgressColumn::kDeviceWorkShare:
      return "device's work [%]";
    case ProgressColumn::kStiffness:
      return "Kd [N m/rad]";
    case ProgressColumn::kDamping:
      return "Bd [N m s/rad]";
    case ProgressColumn::kFaults:
      return "faults";
    case ProgressColumn::kEmergencyStops:
      return "e-stops";
  }
  return "?";
}

double progressValue(const ProgressRow& row, ProgressColumn c) noexcept {
  const SummaryFigures& f = row.figures.figures;
  switch (c) {
    case ProgressColumn::kDuration:
      return row.figures.duration_s;
    case ProgressColumn::kRangeOfMotion:
      return f.samples > 0 ? radToDeg(row.rangeOfMotionRad())
                           : std::numeric_limits<double>::quiet_NaN();
    case ProgressColumn::kPeakQh:
      return f.peak_qh_nm;
    case ProgressColumn::kRmsQh:
      return f.rms_qh_nm;
    case ProgressColumn::kDeviceWorkShare:
      return 100.0 * f.device_work_share;
    case ProgressColumn::kStiffness:
      return orNaN(row.settings_at_start.stiffness_nm_per_rad);
    case ProgressColumn::kDamping:
      return orNaN(row.settings_at_start.damping_nms_per_rad);
    case ProgressColumn::kFaults:
      return row.figures.faults;
    case ProgressColumn::kEmergencyStops:
      return row.figures.emergency_stops;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace hybridarm::core
