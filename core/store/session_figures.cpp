#include "core/store/session_figures.h"

#include <cstdio>
#include <utility>
#include <vector>

#include "core/rt/supervisor_codes.h"
#include "core/store/session_review.h"

namespace hybridarm::core {
namespace {

// The channels in the order accumulate() reads them.
std::vector<std::string> figureChannels(const std::string& j) {
  return {j + ".q",    j + ".truth.Qh", j + ".Qh_estimate", j + ".cmd.motor_torque",
          j + ".Qp",   j + ".Qe",       j + ".cmd.enable",  "truth_valid",
          "state_code"};
}

// One recorded sample as ControlFiguresAccumulator::summarySample() sees the same sample live.
SummarySample summarySample(const RawSeries& chunk, std::size_t i) {
  const auto& c = chunk.channels;
  SummarySample x;
  x.q_rad = c[0].value(i);
  x.qh_from_truth = c[7].words[i] != 0;
  x.qh_nm = x.qh_from_truth ? c[1].value(i) : c[2].value(i);
  x.motor_torque_nm = c[3].value(i);
  x.qp_nm = c[4].value(i);
  x.qe_nm = c[5].value(i);
  x.driven = c[6].words[i] != 0 &&
             (c[8].words[i] & 0xffU) == static_cast<std::uint64_t>(SupervisorState::kRunning);
  return x;
}

}  // namespace

StoredSessionFigures computeSessionFigures(SessionReview& review, std::int64_t session_id) {
  StoredSessionFigures s;
  s.session_id = session_id;
  const SessionDetails details = review.session(session_id);
  s.duration_s = sessionDurationS(details.summary);
  if (!details.joint_names.empty()) {
    s.joint = details.joint_names.front();
    SummaryFiguresAccumulator figures;
    review.forEachChunk(session_id, figureChannels(s.joint), {}, [&](const RawSeries& chunk) {
      for (std::size_t i = 0; i < chunk.t_ns.size(); ++i) figures.add(summarySample(chunk, i));
    });
    s.figures = figures.figures();
  }
  for (const SessionEvent& e : review.events(session_id)) {
    if (e.kind == EventKind::kFault && s.faults++ == 0) s.first_fault = e.text;
    if (e.kind == EventKind::kEmergencyStop) ++s.emergency_stops;
  }
  return s;
}

std::vector<std::string> summaryFigureLines(const StoredSessionFigures& stored) {
  const SummaryFigures& f = stored.figures;
  char duration[64];
  std::snprintf(duration, sizeof duration, "duration: %.3f s of session time", stored.duration_s);
  std::vector<std::string> lines{duration};
  if (f.samples == 0) return lines;
  SummaryFigureText t = summaryFigureText(f);
  lines.push_back(std::move(t.range));
  lines.push_back(std::move(t.interaction));
  if (!t.joint_torque.empty()) lines.push_back(std::move(t.joint_torque));
  lines.push_back(std::move(t.work_share));
  lines.push_back(std::move(t.motor_torque));
  lines.push_back("faults " + std::to_string(stored.faults) +
                  (stored.first_fault.empty() ? "" : ", first: " + stored.first_fault));
  return lines;
}

}  // namespace hybridarm::core
