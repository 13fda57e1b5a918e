#include "core/session/arm_calibration.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "core/model/units.h"
#include "core/session/device_safety_rules.h"
#include "core/store/recorded_motion.h"
#include "core/store/session_recording.h"
#include "core/store/session_review.h"
#include "core/store/session_store.h"

namespace hybridarm::core {
namespace {

constexpr double kCentreDeg = 235.0;
constexpr double kHalfWidthDeg = 25.0;
constexpr double kVelocityShareOfLimit = 0.8;
constexpr double kOmegaStartRadS = 1.0;
constexpr double kOmegaEndMaxRadS = 6.0;  // the paper's sweep
constexpr double kMaxAccelerationRadS2 = 5.0;
// The relaxed arm's own viscosity inside a calibration's N: a nominal relaxed adult shoulder and
// elbow (the simulated relaxed arm's, device/sim/human_model.h). An assumption, parted from the
// fit so that patient in charge compensates the joint's friction only (docs/control.md).
constexpr double kRelaxedArmViscousNms = 0.1;
// A soft impedance with the load adaptation: an arm heavier than the profile's sags at first, and
// the spring catches it before its push reaches the reflex's threshold while the adaptation takes
// the weight over (measured with an arm 56 % heavier in M g l: no yield; with Kd 300 N m/rad
// the reflex yields 30 ms after the drive starts). The fit needs motion, not accuracy.
constexpr double kStiffnessNmPerRad = 50.0;
constexpr double kDampingNmsPerRad = 5.0;
constexpr double kLoadAdaptationS = 0.1;
constexpr double kSweepS = 6.0;
constexpr double kFadeInS = 1.0;
constexpr double kFadeOutS = 1.0;
// Before the sweep the supervisor arms (sensors settled) and the controller approaches the
// sweep's start; after it, a margin at rest.
constexpr double kArmingAndRestS = 2.0;

std::string degrees(double rad) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f deg", radToDeg(rad));
  return buf;
}

nlohmann::json estimateJson(const Estimate& e) { return {{"value", e.value}, {"ci95", e.ci95}}; }

}  // namespace

CalibrationRange defaultCalibrationRange() noexcept {
  return {degToRad(kCentreDeg - kHalfWidthDeg), degToRad(kCentreDeg + kHalfWidthDeg)};
}

CalibrationMotion calibrationMotion(const CalibrationRange& range, const SafetyLimits& limits) {
  const RangeLimits& free_range = limits.range;
  const double velocity_limit_rad_s = limits.velocity.limit_rad_s;
  if (!std::isfinite(range.q_low_rad) || !std::isfinite(range.q_high_rad))
    throw std::invalid_argument("the calibration range must be two finite angles");
  if (!(range.q_high_rad > range.q_low_rad)) {
    throw std::invalid_argument("the calibration range " + degrees(range.q_low_rad) + ".." +
                                degrees(range.q_high_rad) + " must go from the lower angle up");
  }
  const IdentificationOptions identification;
  if (range.q_high_rad - range.q_low_rad < identification.min_range_rad) {
    throw std::invalid_argument("the calibration range spans " +
                                degrees(range.q_high_rad - range.q_low_rad) +
                                ": the arm's weight is told from its friction only over " +
                                degrees(identification.min_range_rad) + " or more");
  }
  if (range.q_low_rad < free_range.soft_min_rad || range.q_high_rad > free_range.soft_max_rad) {
    throw std::invalid_argument("the calibration range " + degrees(range.q_low_rad) + ".." +
                                degrees(range.q_high_rad) + " leaves the joint's free range " +
                                degrees(free_range.soft_min_rad) + ".." +
                                degrees(free_range.soft_max_rad));
  }
  if (!(std::isfinite(velocity_limit_rad_s) && velocity_limit_rad_s > 0.0))
    throw std::invalid_argument("the calibration's velocity limit must be positive");
  CalibrationMotion m;
  TrajectorySpec& t = m.trajectory;
  t.kind = TrajectoryKind::kSweep;
  t.q0_rad = 0.5 * (range.q_low_rad + range.q_high_rad);
  t.qm_rad = 0.5 * (range.q_high_rad - range.q_low_rad);
  t.omega_start_rad_s = kOmegaStartRadS;
  t.omega_end_rad_s =
      std::min({kOmegaEndMaxRadS, kVelocityShareOfLimit * velocity_limit_rad_s / t.qm_rad,
                std::sqrt(kMaxAccelerationRadS2 / t.qm_rad)});
  if (t.omega_end_rad_s <= t.omega_start_rad_s) {
    throw std::invalid_argument("the velocity limit " + std::to_string(velocity_limit_rad_s) +
                                " rad/s is too low to sweep " + degrees(2.0 * t.qm_rad) +
                                " faster than 1 rad/s");
  }
  t.duration_s = kSweepS;
  t.fade_in_s = kFadeInS;
  t.fade_out_s = kFadeOutS;
  t.q_from_rad = t.q0_rad;
  m.duration_s = kArmingAndRestS + kSweepS + kFadeOutS;
  m.stiffness_nm_per_rad = kStiffnessNmPerRad;
  m.damping_nms_per_rad = kDampingNmsPerRad;
  m.load_adaptation_s = kLoadAdaptationS;
  m.load_adaptation_max_nm =
      std::max(0.0, limits.interaction.stop_nm - limits.interaction.yield_nm);
  return m;
}

SessionRequest calibrationSessionRequest(SessionRequest base, const CalibrationRange& range) {
  const SafetyLimits limits = sessionSafetyLimits(base.profile, base.device, base.safety);
  const CalibrationMotion motion = calibrationMotion(range, limits);
  ControllerConfig c;
  c.mode = ControlMode::kRobotInCharge;
  c.use_arm_load = true;  // the device carries the relaxed arm
  c.stiffness_nm_per_rad = motion.stiffness_nm_per_rad;
  c.damping_nms_per_rad = motion.damping_nms_per_rad;
  c.trajectory = motion.trajectory;
  c.load_adaptation_s = motion.load_adaptation_s;
  c.load_adaptation_max_nm = motion.load_adaptation_max_nm;
  base.controller = c;
  base.patient = simulatedPatientScenario(SimulatedPatientKind::kRelaxedArm);
  base.start = {};
  base.start.q_rad = motion.trajectory.q0_rad;
  base.duration_s = motion.duration_s;
  base.drive_at_start = true;
  base.use_patient_calibration = false;
  base.arm_calibration.reset();
  return base;
}

CalibrationOutcome fitArmCalibration(const std::filesystem::path& db_path, std::int64_t session_id,
                                     std::string_view motion_incomplete_reason) {
  CalibrationOutcome r;
  r.session_id = session_id;
  const auto review = SessionReview::open(db_path);
  const RecordedMotion motion = loadRecordedMotion(*review, session_id);
  r.joint = motion.profile.drivenJoint();
  r.gravity_m_s2 = motion.profile.gravity_m_s2;
  r.identified = identifyLoad(r.joint, r.gravity_m_s2, motion.input());
  if (!motion_incomplete_reason.empty())
    r.identified.refusal = std::string(motion_incomplete_reason);
  r.report = identifiedLoadJson(r.identified, r.joint, r.gravity_m_s2);
  return r;
}

void storeArmCalibration(SessionStore& store, std::int64_t patient_id,
                         CalibrationOutcome& outcome) {
  if (!outcome.identified.accepted()) return;
  ArmCalibration c;
  c.patient_id = patient_id;
  c.session_id = outcome.session_id;
  c.created_unix_ns = unixNowNs();
  c.model = armModelOf(outcome.identified);
  c.result_json = outcome.report.dump();
  outcome.calibration_id = store.saveArmCalibration(c);
}

CalibrationOutcome finishArmCalibration(SessionStore& store, std::int64_t patient_id,
                                        std::int64_t session_id,
                                        std::string_view motion_incomplete_reason) {
  CalibrationOutcome r = fitArmCalibration(store.path(), session_id, motion_incomplete_reason);
  storeArmCalibration(store, patient_id, r);
  return r;
}

ArmModel armModelOf(const IdentifiedLoad& r) {
  return {r.inertia_kgm2.value, r.mass_com_x_kgm.value, r.mass_com_y_kgm.value,
          std::max(0.0, r.viscous_nms.value), std::max(0.0, r.coulomb_nm.value)};
}

DeviceProfile calibratedProfile(const DeviceProfile& profile, const ArmModel& arm) {
  DeviceProfile p = profile;
  JointProfile& joint = p.joints.front();  // drivenJoint()
  LoadParams& load = joint.loads.exoskeleton_with_arm;
  if (!(load.mass_kg > 0.0))
    throw std::invalid_argument("the profile's exoskeleton_with_arm load has no mass");
  load.inertia_kgm2 = arm.inertia_kgm2;
  load.com_m = Eigen::Vector2d(arm.mass_com_x_kgm, arm.mass_com_y_kgm) / load.mass_kg;
  // N = the joint's + the relaxed arm's: the controller adds the arm's only when it carries it.
  joint.loads.arm_viscous_nms = std::min(arm.viscous_friction_nms, kRelaxedArmViscousNms);
  joint.params.drive_train.viscous_friction_nms =
      arm.viscous_friction_nms - joint.loads.arm_viscous_nms;
  joint.params.drive_train.coulomb_friction_nm = arm.coulomb_friction_nm;
  return p;
}

DeviceProfile controllerProfile(const SessionRequest& request) {
  return request.arm_calibration
             ? calibratedProfile(request.profile, request.arm_calibration->model)
             : request.profile;
}

nlohmann::json identifiedLoadJson(const IdentifiedLoad& r, const JointProfile& joint, double g) {
  const LoadParams& wa = joint.loads.exoskeleton_with_arm;
  return {{"accepted", r.accepted()},
          {"refusal", r.refusal},
          {"rows", r.rows},
          {"range_deg", radToDeg(r.range_rad)},
          {"residual_rms_nm", r.residual_rms_nm},
          {"relative_residual", r.relative_residual},
          {"inertia_kgm2", estimateJson(r.inertia_kgm2)},
          {"mass_com_x_kgm", estimateJson(r.mass_com_x_kgm)},
          {"mass_com_y_kgm", estimateJson(r.mass_com_y_kgm)},
          {"gravity_moment_nm", estimateJson(r.gravity_moment_nm)},
          {"com_angle_deg", radToDeg(r.com_angle_rad)},
          {"viscous_nms", estimateJson(r.viscous_nms)},
          {"coulomb_nm", estimateJson(r.coulomb_nm)},
          {"profile",
           {{"inertia_kgm2", wa.inertia_kgm2},
            {"gravity_moment_nm", g * wa.mass_kg * wa.com_m.norm()},
            {"com_angle_deg", radToDeg(std::atan2(wa.com_m.y(), wa.com_m.x()))},
            {"viscous_nms", joint.params.drive_train.viscous_friction_nms},
            {"coulomb_nm", joint.params.drive_train.coulomb_friction_nm}}}};
}

nlohmann::json armCalibrationJson(const std::optional<ArmCalibration>& c) {
  if (!c) return nullptr;
  return {{"id", c->id},
          {"session_id", c->session_id},
          {"created_unix_ns", c->created_unix_ns},
          {"inertia_kgm2", c->model.inertia_kgm2},
          {"mass_com_x_kgm", c->model.mass_com_x_kgm},
          {"mass_com_y_kgm", c->model.mass_com_y_kgm},
          {"viscous_friction_nms", c->model.viscous_friction_nms},
          {"coulomb_friction_nm", c->model.coulomb_friction_nm}};
}

}  // namespace hybridarm::core
