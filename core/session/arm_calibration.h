#pragma once
/// Calibrating a patient's arm (#20, docs/control.md "Calibrating the arm"): the guarded motion
/// that excites the load, the arm model the controller takes from the identification
/// (core/analysis/arm_identification.h), and the profile the controller then runs with. The
/// plant's truth is never touched here: a calibration changes what the controller believes.
/// No Qt; not real-time. Units SI (rad, rad/s, kg m^2, kg m, N m, N m s/rad).

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string_view>

#include "core/analysis/arm_identification.h"
#include "core/control/trajectory.h"
#include "core/profile/device_profile.h"
#include "core/safety/safety_limits.h"
#include "core/session/session_request.h"
#include "core/store/store_types.h"

namespace hybridarm::core {

/// The range the clinician lets the calibration move the arm through.
struct CalibrationRange {
  double q_low_rad = 0.0;
  double q_high_rad = 0.0;
};

/// The default range: the paper's working point q0 = 235 deg, +-25 deg.
[[nodiscard]] CalibrationRange defaultCalibrationRange() noexcept;

/// The calibration's motion, driven robot in charge with a relaxed arm under the supervisor and
/// its interaction reflex: a sweep (6) around the range's centre, amplitude half its width,
/// faded in and out, its frequency rising from 1 rad/s to where the peak velocity reaches 80 %
/// of the session's velocity limit or the peak acceleration 5 rad/s^2, whichever is first (an
/// arm's inertia off by 0.5 kg m^2 then errs by 2.5 N m, within the reflex's threshold).
/// The arm may be heavier than the profile's: the controller's load adaptation
/// (ControllerConfig::load_adaptation_s) carries up to the difference between the reflex's stop
/// and yield thresholds, so that what it does not count as a push plus the yield threshold stays
/// at the hard ceiling. duration_s: the session's length, the time the supervisor needs to arm
/// included.
struct CalibrationMotion {
  TrajectorySpec trajectory;
  double duration_s = 0.0;
  double stiffness_nm_per_rad = 0.0;  ///< Kd of the calibration's robot-in-charge motion
  double damping_nms_per_rad = 0.0;   ///< Bd
  double load_adaptation_s = 0.0;
  double load_adaptation_max_nm = 0.0;
};

/// Throws std::invalid_argument, in the clinician's words, for a range that is not finite, is
/// inverted, spans less than the identification's 20 deg or leaves the free range (the soft
/// limits of `limits.range`), or a velocity limit that is not positive.
[[nodiscard]] CalibrationMotion calibrationMotion(const CalibrationRange& range,
                                                  const SafetyLimits& limits);

/// The calibration's session (GUI and CLI alike): `base` (device, profile, record, the simulated
/// plant's truth, the session's safety overrides, clock) with the calibration's motion robot in
/// charge, a relaxed arm in the simulation, the profile's model (use_patient_calibration off: a
/// calibration never builds on an earlier one), driven from its first cycle, and the motion's
/// duration. Throws std::invalid_argument as calibrationMotion() and sessionSafetyLimits() do.
[[nodiscard]] SessionRequest calibrationSessionRequest(SessionRequest base,
                                                       const CalibrationRange& range);

/// What a calibration found, and whether it was stored.
struct CalibrationOutcome {
  std::int64_t session_id = 0;
  std::optional<std::int64_t> calibration_id;  ///< set when the fit was accepted and stored
  IdentifiedLoad identified;
  nlohmann::json report;  ///< identifiedLoadJson()
  JointProfile joint{};   ///< the recorded profile's driven joint, the fit's reference
  double gravity_m_s2 = 0.0;
};

/// The fit of the closed calibration session `session_id`, read through a connection of its own
/// to the database at `db_path`: safe on a worker thread while the store is in use elsewhere.
/// A `motion_incomplete_reason` refuses the fit with it. Throws StoreError.
[[nodiscard]] CalibrationOutcome fitArmCalibration(const std::filesystem::path& db_path,
                                                   std::int64_t session_id,
                                                   std::string_view motion_incomplete_reason);
/// Stores an accepted fit for patient `patient_id` and sets outcome.calibration_id; a refused
/// one stores nothing. Throws StoreError.
void storeArmCalibration(SessionStore& store, std::int64_t patient_id, CalibrationOutcome& outcome);

/// After the calibration's session `session_id` of patient `patient_id` has closed: identifies
/// the load from its record in `store`'s database and, when the fit is accepted and the motion
/// ran to its end (`motion_completed`: not stopped, not faulted), stores it for the patient.
/// Otherwise nothing is stored and identified.refusal says why. Throws StoreError.
[[nodiscard]] CalibrationOutcome finishArmCalibration(SessionStore& store, std::int64_t patient_id,
                                                      std::int64_t session_id,
                                                      std::string_view motion_incomplete_reason);

/// The controller's model from an accepted identification: Jl, M rho, N, Tc. A friction
/// estimate below zero (noise around a joint without it) is taken as zero.
[[nodiscard]] ArmModel armModelOf(const IdentifiedLoad& identified);

/// `profile` with its driven joint's exoskeleton_with_arm load (4.2) and friction (11) replaced
/// by `arm`'s: the mass stays the profile's, the centre of mass is M rho / M. The exoskeleton
/// alone (4.1) stays the profile's: the calibration cannot part it from the arm. The fitted N
/// holds the relaxed arm's own viscosity: a nominal 0.1 N m s/rad of it (at most N) becomes
/// JointLoads::arm_viscous_nms, which the controller adds only while it carries the arm, and the
/// rest is the joint's.
[[nodiscard]] DeviceProfile calibratedProfile(const DeviceProfile& profile, const ArmModel& arm);

/// The profile the session's controller models the joint by: the request's, calibrated by its
/// arm_calibration if it has one. The simulated start's gravity balance uses it too (a therapist
/// leaves the device balanced for the model in force); the plant's truth never does.
[[nodiscard]] DeviceProfile controllerProfile(const SessionRequest& request);

/// The identification's report, as identify --json prints it and the store keeps it: each
/// estimate with its 95 % interval, the residual, the refusal, and the profile's values beside.
[[nodiscard]] nlohmann::json identifiedLoadJson(const IdentifiedLoad& identified,
                                                const JointProfile& joint, double gravity_m_s2);

/// What a session's record says about the arm model its controller ran with: the calibration's
/// id, its session and values, or null for the profile's.
[[nodiscard]] nlohmann::json armCalibrationJson(const std::optional<ArmCalibration>& calibration);

}  // namespace hybridarm::core
