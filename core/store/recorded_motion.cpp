#include "core/store/recorded_motion.h"

#include <array>

#include "core/plant/plant.h"
#include "core/rt/supervisor_codes.h"
#include "core/store/store_error.h"

namespace hybridarm::core {

IdentificationInput RecordedMotion::input() const {
  return {t_s, q_rad, pa_kpa, pb_kpa, motor_torque_nm, driving};
}

RecordedMotion loadRecordedMotion(SessionReview& review, std::int64_t session_id) {
  const SessionDetails details = review.session(session_id);
  RecordedMotion m;
  m.profile = parseProfile(details.profile_json, "the session's recorded profile");
  m.joint_name = m.profile.drivenJoint().params.name;
  const std::string& j = m.joint_name;
  const std::array<std::string, 6> names{
      j + ".q", j + ".pa", j + ".pb", j + ".motor_torque_actual", j + ".drive_state", "state_code"};
  const RawSeries raw = review.loadRaw(session_id, names);
  if (raw.t_ns.empty()) {
    throw StoreError(StoreErrorKind::kInvalidArgument,
                     "session " + std::to_string(session_id) + " has no recorded samples");
  }
  const std::size_t n = raw.t_ns.size();
  for (auto* v : {&m.t_s, &m.q_rad, &m.pa_kpa, &m.pb_kpa, &m.motor_torque_nm, &m.driving})
    v->resize(n);
  const auto running = static_cast<double>(SupervisorState::kRunning);
  const auto enabled = static_cast<double>(DriveState::kEnabled);
  for (std::size_t i = 0; i < n; ++i) {
    m.t_s[i] = static_cast<double>(raw.t_ns[i] - raw.t_ns.front()) * 1e-9;
    m.q_rad[i] = raw.channels[0].value(i);
    m.pa_kpa[i] = raw.channels[1].value(i);
    m.pb_kpa[i] = raw.channels[2].value(i);
    m.motor_torque_nm[i] = raw.channels[3].value(i);
    m.driving[i] =
        raw.channels[4].value(i) == enabled && raw.channels[5].value(i) == running ? 1.0 : 0.0;
  }
  return m;
}

}  // namespace hybridarm::core
