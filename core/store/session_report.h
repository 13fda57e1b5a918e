#pragma once
/// What a session's report for the patient file holds (#17), gathered from the record: the
/// patient's code (the name only when asked for and recorded), therapist, times, device, profile
/// and its SHA-256, mode, the controller's settings at the start and every parameter change,
/// the summary figures (computeSessionFigures, in summaryFigureLines' words: what `sessions
/// show` prints) and the events. Without the name the report is pseudonymised: no patient name
/// and no free text of therapists' notes (as `sessions export --pseudonymize`, which may name
/// the patient); the therapist stays, whose report it is. Rendered by ui/session_report.h.
/// Units: the record's (SI, angles in rad; the figure lines in deg). Thread: the caller's, with
/// its own SessionReview. Throws StoreError as SessionReview does.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/store/session_figures.h"
#include "core/store/store_types.h"

namespace hybridarm::core {

class SessionReview;

struct SessionReportOptions {
  bool with_name = false;  ///< print the patient's name (where one is recorded)
};

struct SessionReportData {
  SessionDetails details{};
  std::string patient_code;
  std::string patient_name;  ///< "" unless with_name and recorded
  StoredSessionFigures figures{};
  std::vector<std::string> figure_lines;                      ///< summaryFigureLines(figures)
  std::vector<std::pair<std::string, std::string>> settings;  ///< "controller.<path>", JSON value
  std::vector<ParameterChange> changes;
  std::vector<SessionEvent> events;  ///< notes' text "" when pseudonymised
  bool pseudonymised = true;
};

[[nodiscard]] SessionReportData collectSessionReport(SessionReview& review, std::int64_t session_id,
                                                     const SessionReportOptions& options);

}  // namespace hybridarm::core
