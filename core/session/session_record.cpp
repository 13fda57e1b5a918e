#include "core/session/session_record.h"

#include <sha2.h>

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>

#include "core/control/controller_config_json.h"
#include "core/safety/safety_limits_json.h"
#include "core/session/arm_calibration.h"
#include "core/session/therapy_session.h"
#include "core/store/session_recording.h"

namespace hybridarm::core {
namespace {

nlohmann::json optionalNumber(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json();
}

}  // namespace

std::string profileSha256(std::string_view text) {
  std::array<char, SHA256_DIGEST_STRING_LENGTH> hex{};
  SHA256Data(reinterpret_cast<const std::uint8_t*>(text.data()), text.size(), hex.data());
  return {hex.data(), SHA256_DIGEST_LENGTH * 2};
}

nlohmann::json sessionParametersJson(const SessionRequest& r, const SessionPlant& plant,
                                     const DeviceSafetyRule& rule,
                                     std::string_view profile_sha256) {
  nlohmann::json o;
  o["controller"] = r.controller ? controllerConfigJson(*r.controller) : nlohmann::json();
  o["device"] = plant.parameters();
  // The arm model the controller ran with: the patient's calibration, or null for the profile's.
  o["arm_calibration"] = armCalibrationJson(r.arm_calibration);
  o["safety"] = {
      {"rule", rule.name},
      {"reason", rule.reason},
      {"overrides", {{"velocity_limit_rad_s", optionalNumber(r.safety.velocity_limit_rad_s)}}}};
  o["run"] = {{"clock", r.clock == ClockMode::kRealtime ? "realtime" : "simulated"},
              {"duration_s", r.duration_s > 0.0 ? nlohmann::json(r.duration_s) : nlohmann::json()},
              {"drive_at_start", r.drive_at_start},
              {"control_period_s", r.profile.control_period_s}};
  o["profile"] = {
      {"name", r.profile.name}, {"source", r.profile_source}, {"sha256", profile_sha256}};
  return o;
}

SessionInfo sessionInfoFor(const SessionRequest& r, const SessionPlant& plant,
                           const TherapySession& session) {
  SessionInfo info;
  info.patient_id = r.record.patient_id;
  info.therapist = r.record.therapist;
  info.started_unix_ns = unixNowNs();
  info.device_kind = std::string(deviceKindName(r.device));
  info.device_name = std::string(session.plantName());
  info.profile_name = r.profile.name;
  info.profile_json = r.profile_text;
  info.profile_sha256 = session.profileSha256();
  info.parameters_json = session.parametersJson();
  info.safety_limits_json = safetyLimitsJsonText(session.limits());
  info.mode = r.controller ? std::string(modeRecordName(r.controller->mode)) : "passive";
  info.rate_hz = 1.0 / session.periodSeconds();
  info.joint_names = plant.jointNames();
  return info;
}

}  // namespace hybridarm::core
