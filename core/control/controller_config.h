#pragma once
/// Settings of the hybrid impedance controller: therapy mode, impedance, trajectory, the
/// pneumatic drive's share and the blending of changes. A value type; validation against the
/// profile lives in validateControllerConfig(). Units SI (N m/rad, N m s/rad, rad), kPa, Hz, s.

#include <cstdint>
#include <optional>
#include <string>

#include "core/control/pressure_controller.h"
#include "core/control/state_estimator.h"
#include "core/control/trajectory.h"
#include "core/model/load.h"
#include "core/profile/device_profile.h"

namespace hybridarm::core {

enum class ControlMode : std::uint8_t {
  kPatientInCharge,  ///< transparent: Q = Qr model (Qd = 0 or a low stiffness)
  kRobotInCharge,    ///< trajectory following with Kd and Bd
  kAssistResist,     ///< Kd as a spring toward the target plus a programmable resistive load
};

std::string_view controlModeName(ControlMode m);

/// How the pneumatic drive's set-points are chosen.
enum class PneumaticMode : std::uint8_t {
  kLowFrequency,    ///< track the low-frequency part of the torque command (the paper's split)
  kGravityBalance,  ///< hold the pressures that balance gravity at balance_q0_rad
  kFixed,           ///< hold pa_kpa and pb_kpa as set
};

struct PneumaticConfig {
  PneumaticMode mode = PneumaticMode::kLowFrequency;
  double lowpass_hz = 0.5;          ///< cut-off of the low-frequency part (kLowFrequency)
  double cocontraction_kpa = 20.0;  ///< pressure of the less loaded bundle: passive stiffness
  double rate_limit_kpa_s = 300.0;  ///< slew limit of each set-point: the muscles are slow
  double balance_q0_rad = 0.0;      ///< kGravityBalance
  double pa_kpa = 0.0;              ///< kFixed
  double pb_kpa = 0.0;              ///< kFixed
};

struct ResistiveLoad {
  double viscous_nms_per_rad = 0.0;   ///< torque -B q' against the patient's motion
  double constant_nm = 0.0;           ///< a constant torque against the motion (smoothed at rest)
  double velocity_band_rad_s = 0.05;  ///< tanh smoothing of the constant torque's sign
};

struct ControllerConfig {
  ControlMode mode = ControlMode::kPatientInCharge;
  double stiffness_nm_per_rad = 0.0;  ///< Kd in (4)
  double damping_nms_per_rad = 0.0;   ///< Bd: the damping the paper omits (docs/control.md)
  TrajectorySpec trajectory;          ///< the target motion (robot in charge, assist/resist)
  ResistiveLoad resist;               ///< assist/resist only
  bool use_arm_load = false;  ///< model the exoskeleton + arm (true) or the exoskeleton alone
  /// Arm-weight support (#20): the share 0..1 of the arm's weight the device carries when the
  /// patient carries their own arm (use_arm_load false; patient in charge, assist). The arm is the
  /// exoskeleton_with_arm load (the patient's calibration, if any) less the exoskeleton alone;
  /// its gravity torque (10) joins the model's, so the pneumatic drive takes it where it can (its
  /// low-frequency share, or the balance pressures) and the motor the rest. Changed bumplessly.
  /// With use_arm_load the device carries the whole arm already and this is not used.
  double arm_support = 0.0;
  double inertia_compensation = 1.0;  ///< share of QJm + QJl compensated in Qf, 0..1
  /// The friction observer (#20, docs/control.md "The friction observer"): where the patient
  /// leads (patient in charge, assist, a yield), the velocity and acceleration of the model come
  /// from a second estimator on the motor's encoder through the gear (0x6064, 2.5 times finer at
  /// the joint than the joint's own), and sign(q') of (11) is smoothed over the narrower band
  /// ControllerTuning::observed_friction_band_rad_s. Needs the drive's position (falls back to the
  /// joint encoder without it). Off: the paper's controller on the joint encoder alone.
  bool observe_friction = false;
  PneumaticConfig pneumatic;
  double blend_time_s = 0.5;          ///< bumpless transfer of a mode or parameter change
  double approach_speed_rad_s = 0.5;  ///< peak speed of the move to a trajectory's start
  /// The calibration's load adaptation (#20, docs/control.md "Calibrating the arm"); robot in
  /// charge only. > 0: an integral of the impedance torque Qd with this time constant [s] carries
  /// what the model lacks (an arm heavier than the profile's), bounded by load_adaptation_max_nm;
  /// it counts as the model's, not as a push toward the patient. 0: off, as in therapy.
  double load_adaptation_s = 0.0;
  double load_adaptation_max_nm = 6.0;  ///< [N m at the joint], 0..12
};

/// Fixed settings of the loop: estimator and pressure loop.
struct ControllerTuning {
  EstimatorParams estimator;
  PressureLoopParams pressure_loop;
  double enable_ramp_s = 0.2;  ///< torque ramp-in after an enable
  /// sign(q') of (11) smoothed as tanh(q' / band) [rad/s]: on the joint encoder's estimate, whose
  /// noise at rest would toggle a printed sign every cycle, and on the friction observer's (finer,
  /// so narrower; never below the joint's own creep band of sliding, docs/control.md).
  double friction_band_rad_s = 0.02;
  double observed_friction_band_rad_s = 0.007;
};

inline constexpr double kPatientInChargeMaxStiffness = 5.0;  ///< N m/rad: "a low stiffness"

/// The highest Kd the mode allows on a joint of these ratings [N m/rad]: the profile's
/// stiffness_max_nm_per_rad, and at most the "low stiffness" in patient in charge. Bd and the
/// frequencies: ratings.damping_max_nms_per_rad, ratings.frequency_max_rad_s.
[[nodiscard]] double maxStiffness(ControlMode mode, const ControllerRatings& ratings) noexcept;

/// The first problem with a configuration for this joint, as a sentence naming the field, its value
/// and the allowed range (the UI shows it beside the field); nullopt when it can be applied.
std::optional<std::string> checkControllerConfig(const ControllerConfig& config,
                                                 const JointProfile& joint);

/// The fastest the reference of a harmonic or a sweep moves [rad/s]: qm w at its highest
/// frequency (a fade only lowers it); 0 for the other kinds.
[[nodiscard]] double peakTrajectoryVelocity(const TrajectorySpec& t) noexcept;

/// A motion the robot drives must stay below the supervisor's joint-velocity limit `limit_rad_s`:
/// the sentence why not, or nullopt (the patient in charge moves at their own pace: never refused).
std::optional<std::string> checkMotionAgainstVelocityLimit(const ControllerConfig& config,
                                                           double limit_rad_s);

}  // namespace hybridarm::core
