#pragma once
/// A recorded session's motion of its driven joint, as the load's identification takes it (#20,
/// core/analysis/arm_identification.h): the angle, the bundle pressures and the drive's torque of
/// every sample, with where the device drove the joint. The profile is the session's own, as it
/// was recorded. Not real-time; throws StoreError (no such session, no samples) and
/// core::ProfileError (a recorded profile this build cannot read).

#include <cstdint>
#include <string>
#include <vector>

#include "core/analysis/arm_identification.h"
#include "core/profile/device_profile.h"
#include "core/store/session_review.h"

namespace hybridarm::core {

struct RecordedMotion {
  DeviceProfile profile;   ///< the session's, parsed from its record
  std::string joint_name;  ///< the driven joint, whose channels these are
  std::vector<double> t_s;
  std::vector<double> q_rad;
  std::vector<double> pa_kpa;
  std::vector<double> pb_kpa;
  std::vector<double> motor_torque_nm;
  std::vector<double> driving;  ///< 1: supervisor running and the drive enabled

  /// Views of the vectors above: valid while this object lives and is not changed.
  [[nodiscard]] IdentificationInput input() const;
};

[[nodiscard]] RecordedMotion loadRecordedMotion(SessionReview& review, std::int64_t session_id);

}  // namespace hybridarm::core
