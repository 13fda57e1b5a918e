#include "core/store/session_report.h"

#include <nlohmann/json.hpp>

#include "core/store/session_review.h"

namespace hybridarm::core {
namespace {

// The controller's settings as recorded ({"controller": {"controller.<path>": value}}); none for
// the passive drives or a record without them.
std::vector<std::pair<std::string, std::string>> settingsOf(const std::string& parameters_json) {
  std::vector<std::pair<std::string, std::string>> out;
  const nlohmann::json p = nlohmann::json::parse(parameters_json, nullptr, false);
  if (!p.is_object() || !p.contains("controller") || !p["controller"].is_object()) return out;
  for (const auto& [name, value] : p["controller"].items()) out.emplace_back(name, value.dump());
  return out;
}

}  // namespace

SessionReportData collectSessionReport(SessionReview& review, std::int64_t session_id,
                                       const SessionReportOptions& options) {
  SessionReportData r;
  r.details = review.session(session_id);
  r.patient_code = r.details.summary.patient_code;
  r.pseudonymised = !options.with_name;
  if (options.with_name) {
    if (const auto patient = review.patient(r.details.summary.patient_id))
      r.patient_name = patient->info.name;
  }
  r.figures = computeSessionFigures(review, session_id);
  r.figure_lines = summaryFigureLines(r.figures);
  r.settings = settingsOf(r.details.parameters_json);
  r.changes = review.parameterChanges(session_id);
  r.events = review.events(session_id);
  if (r.pseudonymised) {
    for (SessionEvent& e : r.events) {
      if (e.kind == EventKind::kNote && e.actor == Actor::kTherapist) e.text.clear();
    }
  }
  return r;
}

}  // namespace hybridarm::core
