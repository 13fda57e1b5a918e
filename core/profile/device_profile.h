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

/// A profile that cannot be used. what() names the source, the field, its value and what is allowed.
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
  LoadParams exoskeleton;            ///< 4.1 patient in charge: the exoskeleton alone
  LoadParams exoskeleton_with_arm;   ///< 4.2 robot in charge: exoskeleton + arm of a 70 kg person
};

struct JointProfile {
  JointParams params;
  JointLoads loads;
};

struct DeviceProfile {
  std::string name;
  std::string description;
  double gravity_m_s2 = 9.81;
  /// The control loop's period on every device, simulated or real [s]: "control_period_ms" in the
  /// file (0.5 .. 10 ms; 1 ms when absent).
  double control_period_s = 1e-3;
  std::vector<JointProfile> joints;  ///< 1..4 joints; the paper parameterises J2 only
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
