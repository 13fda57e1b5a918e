#pragma once
/// The device profile: every parameter of the exoskeleton the models need, read from JSON
/// (resources/profiles/*.json, format documented in docs/model.md). Angles are degrees in the file
/// and radians here. Not real-time: parse at start-up, then pass by const reference.

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "core/model/joint_model.h"
#include "core/model/load.h"
#include "core/profile/can_profile.h"

namespace hybridarm::core {

/// A profile that cannot be used. what() names the source, the field, its value and what is
/// allowed.
class ProfileError : public std::runtime_error {
 public:
  ProfileError(std::string field, const std::string& message)
      : std::runtime_error(message), field_(std::move(field)) {}
  /// The offending field as a JSON path, e.g. "joints[0].bundle_a.k0_n_per_m2" ("" for the file).
  [[nodiscard]] const std::string& field() const { return field_; }

 private:
  std::string field_;
};

/// The loads a joint can carry (paper section 4).
struct JointLoads {
  LoadParams exoskeleton;           ///< 4.1 patient in charge: the exoskeleton alone
  LoadParams exoskeleton_with_arm;  ///< 4.2 robot in charge: exoskeleton + arm of a 70 kg person
  /// The relaxed arm's own viscous torque coefficient [N m s/rad] inside a calibration's N (#20,
  /// core/session/arm_calibration.h): the controller adds it to the joint's N (11) only when it
  /// carries the arm (robot in charge); in patient in charge the arm's viscosity is the
  /// patient's. 0 for the profile's own model, whose N is the joint's alone. Not in the file.
  double arm_viscous_nms = 0.0;
};

/// What the device is rated to do to the patient through a driven joint (#16 "limits without
/// bounds"): the ceilings of the controller's settings that checkControllerConfig() enforces for
/// the GUI and the CLI alike. From the profile's "safety" section (device-wide), each bounded by
/// parseProfile(); the defaults are the ceilings the code held before.
struct ControllerRatings {
  /// "stiffness_max_nm_per_rad" 1..1000 (500): Kd of robot in charge and assist.
  double stiffness_max_nm_per_rad = 500.0;
  /// "damping_max_nms_per_rad" 0.1..100 (50): Bd.
  double damping_max_nms_per_rad = 50.0;
  /// "frequency_max_rad_s" 0.1..12 (12): a harmonic's or a sweep's frequency.
  double frequency_max_rad_s = 12.0;
};

struct JointProfile {
  JointParams params;
  JointLoads loads;
  ControllerRatings ratings{};  ///< the profile's "safety" section's, copied to every joint
};

/// The profile's "safety" section (optional, and every field in it; docs/safety.md): the ratings
/// that bound what a session may set, and the thresholds the device's builder, not the code,
/// decides. Each is itself bounded by parseProfile() (the ranges below).
struct ProfileSafety {
  /// The highest joint-velocity limit a session may set [rad/s]: "velocity_limit_max_deg_s",
  /// 30..720 (400).
  double velocity_limit_max_rad_s = 400.0 * 3.14159265358979323846 / 180.0;
  /// The interaction-torque reflex (docs/safety.md "The interaction-torque reflex") [N m at the
  /// joint]: "interaction_yield_nm" 0.5..20 (6), the default and the ceiling of a patient's
  /// threshold; "interaction_stop_nm" above it ..30 (12), a safe stop at once; above the threshold
  /// "interaction_persist_ms" 10..5000 (500) after yielding, a safe stop.
  double interaction_yield_nm = 6.0;
  double interaction_stop_nm = 12.0;
  double interaction_persist_s = 0.5;
  /// The watchdogs' sliding windows: "watchdog_window_ms" 10..10000 (1000), and at most
  /// "watchdog_bad_exchanges_per_window" missed or late exchanges and
  /// "watchdog_overruns_per_window" overruns in any one window, each 1..10000 (20).
  double watchdog_window_s = 1.0;
  std::uint32_t watchdog_bad_exchanges_per_window = 20;
  std::uint32_t watchdog_overruns_per_window = 20;
  /// The joint encoder against the drive's motor position through the gear ratio, belt compliance
  /// allowed for: "position_disagreement_deg" 0.2..20 (2).
  double position_disagreement_rad = 2.0 * 3.14159265358979323846 / 180.0;
  /// The operator interface's lease: a session whose screen stops taking telemetry this long is
  /// stopped, "operator_lease_ms" 100..5000 (500).
  double operator_lease_s = 0.5;
  /// The controller's ceilings (ControllerRatings), which parseProfile() copies to each joint.
  ControllerRatings controller{};
};

struct DeviceProfile {
  std::string name;
  std::string description;
  double gravity_m_s2 = 9.81;
  /// The control loop's period on every device, simulated or real [s]: "control_period_ms" in the
  /// file (0.5 .. 10 ms; 1 ms when absent).
  double control_period_s = 1e-3;
  std::vector<JointProfile> joints;  ///< 1..4 joints; the paper parameterises J2 only
  ProfileSafety safety;              ///< the "safety" section (optional)
  std::optional<CanProfile> can;     ///< the "can" section (optional; needed by --plant can)

  /// The joint called `name`, or nullptr.
  [[nodiscard]] const JointProfile* findJoint(std::string_view name) const;
  /// The joint a session drives and supervises: the first of `joints` (parseProfile() requires
  /// at least one). Its name names the recorded channels ("J2.q").
  [[nodiscard]] const JointProfile& drivenJoint() const { return joints.front(); }
};

/// Parses and validates a profile. `source` names it in error messages (a path or "<built-in>").
/// Throws ProfileError on malformed JSON, a missing or unknown field, a wrong type, a non-finite
/// number, a value out of range or inconsistent geometry.
DeviceProfile parseProfile(std::string_view json_text, std::string_view source);

/// Reads and parses a profile file. Throws ProfileError (also when the file cannot be read).
DeviceProfile loadProfileFile(const std::filesystem::path& path);

/// The built-in default profile: resources/profiles/paper-j2.json, compiled in.
std::string_view defaultProfileText();
DeviceProfile defaultProfile();

}  // namespace hybridarm::core
