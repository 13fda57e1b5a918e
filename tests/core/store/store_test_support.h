#pragma once
// Helpers for the store's tests: a temporary directory, file bytes, a session to record into,
// a field-by-field comparison of TelemetrySamples (written out here, independent of the channel
// table, so a field the table forgets shows up as a mismatch), and a recorder run.

#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <bit>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>

#include "core/rt/spsc_ring.h"
#include "core/rt/telemetry_sample.h"
#include "core/store/recorder.h"
#include "core/store/session_store.h"

namespace hybridarm::test {

namespace fs = std::filesystem;

class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "hybridarm-store-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    std::error_code ec;
    fs::permissions(path_, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(path_, ec);
  }
  [[nodiscard]] const fs::path& path() const { return path_; }
  [[nodiscard]] fs::path file(const std::string& name) const { return path_ / name; }

 private:
  fs::path path_;
};

inline std::string fileBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void writeBytes(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << bytes;
}

inline core::SessionInfo sessionInfoFor(std::int64_t patient_id,
                                        std::vector<std::string> joints = {"J2"}) {
  core::SessionInfo info;
  info.patient_id = patient_id;
  info.therapist = "Dr. Example";
  info.started_unix_ns = 1'797'000'000'000'000'000;
  info.device_kind = "sim";
  info.device_name = "sim";
  info.profile_name = "paper-j2";
  info.profile_json = R"({"name":"paper-j2"})";
  info.profile_sha256 = std::string(64, 'a');
  info.parameters_json = R"({"controller":{"stiffness_nm_per_rad":2.5}})";
  info.safety_limits_json = R"({"velocity":{"limit_rad_s":3.14}})";
  info.mode = "patient_in_charge";
  info.rate_hz = 1000.0;
  info.joint_names = std::move(joints);
  return info;
}

/// A patient and an open session in `store`; returns the session id.
inline std::int64_t beginTestSession(core::SessionStore& store, const std::string& code = "P-0001",
                                     std::vector<std::string> joints = {"J2"}) {
  core::PatientInfo p;
  p.code = code;
  p.name = "Anna Example";
  p.birth_year = 1961;
  p.affected_side = core::AffectedSide::kLeft;
  p.notes = "left hemiparesis since 2024";
  const auto existing = store.findPatient(code);
  const std::int64_t patient = existing ? existing->id : store.createPatient(p);
  return store.beginSession(sessionInfoFor(patient, std::move(joints)));
}

inline bool sameBits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

/// Every field, doubles bit for bit. Returns the first difference, "" when equal.
inline std::string sampleDifference(const core::TelemetrySample& a,
                                    const core::TelemetrySample& b) {
#define HYBRIDARM_CMP(field) \
  if (!(a.field == b.field)) return #field;
#define HYBRIDARM_CMPD(field) \
  if (!sameBits(a.field, b.field)) return #field;
  HYBRIDARM_CMP(cycle)
  HYBRIDARM_CMP(loop_time_ns)
  HYBRIDARM_CMP(plant_time_ns)
  HYBRIDARM_CMP(wake_latency_ns)
  HYBRIDARM_CMP(compute_ns)
  HYBRIDARM_CMP(missed_deadlines)
  HYBRIDARM_CMP(overrun)
  HYBRIDARM_CMP(emergency_stop)
  HYBRIDARM_CMP(read_status)
  HYBRIDARM_CMP(write_status)
  HYBRIDARM_CMP(sensors.timestamp_ns)
  HYBRIDARM_CMP(sensors.sequence)
  HYBRIDARM_CMP(sensors.joint_count)
  HYBRIDARM_CMP(sensors.truth_valid)
  HYBRIDARM_CMP(sensors.emergency_stop_contact)
  HYBRIDARM_CMP(command.sequence)
  HYBRIDARM_CMP(command.joint_count)
  HYBRIDARM_CMP(outputs.supervisor_state)
  HYBRIDARM_CMP(outputs.fault)
  HYBRIDARM_CMP(outputs.active_limits)
  for (std::size_t j = 0; j < core::kMaxJoints; ++j) {
    HYBRIDARM_CMPD(sensors.joints[j].q_rad)
    HYBRIDARM_CMPD(sensors.joints[j].pa_kpa)
    HYBRIDARM_CMPD(sensors.joints[j].pb_kpa)
    HYBRIDARM_CMPD(sensors.joints[j].motor_torque_actual_nm)
    HYBRIDARM_CMPD(sensors.joints[j].motor_velocity_rad_s)
    HYBRIDARM_CMP(sensors.joints[j].drive_state)
    HYBRIDARM_CMP(sensors.joints[j].drive_error_code)
    HYBRIDARM_CMPD(sensors.truth[j].q_rad)
    HYBRIDARM_CMPD(sensors.truth[j].qd_rad_s)
    HYBRIDARM_CMPD(sensors.truth[j].qdd_rad_s2)
    HYBRIDARM_CMPD(sensors.truth[j].pa_kpa)
    HYBRIDARM_CMPD(sensors.truth[j].pb_kpa)
    HYBRIDARM_CMPD(sensors.truth[j].motor_torque_nm)
    HYBRIDARM_CMPD(sensors.truth[j].interaction_torque_nm)
    HYBRIDARM_CMPD(sensors.truth[j].pneumatic_torque_nm)
    HYBRIDARM_CMP(command.joints[j].enable)
    HYBRIDARM_CMPD(command.joints[j].motor_torque_nm)
    HYBRIDARM_CMP(command.joints[j].bundle_a.mode)
    HYBRIDARM_CMPD(command.joints[j].bundle_a.inlet_opening)
    HYBRIDARM_CMPD(command.joints[j].bundle_a.exhaust_opening)
    HYBRIDARM_CMPD(command.joints[j].bundle_a.pressure_setpoint_kpa)
    HYBRIDARM_CMP(command.joints[j].bundle_b.mode)
    HYBRIDARM_CMPD(command.joints[j].bundle_b.inlet_opening)
    HYBRIDARM_CMPD(command.joints[j].bundle_b.exhaust_opening)
    HYBRIDARM_CMPD(command.joints[j].bundle_b.pressure_setpoint_kpa)
    HYBRIDARM_CMPD(outputs.joints[j].target_q_rad)
    HYBRIDARM_CMPD(outputs.joints[j].qr_nm)
    HYBRIDARM_CMPD(outputs.joints[j].qp_nm)
    HYBRIDARM_CMPD(outputs.joints[j].qe_nm)
    HYBRIDARM_CMPD(outputs.joints[j].qm_nm)
    HYBRIDARM_CMPD(outputs.joints[j].qh_estimate_nm)
    HYBRIDARM_CMP(outputs.joints[j].phase)
    HYBRIDARM_CMP(outputs.joints[j].qd_nm)
    HYBRIDARM_CMPD(sensors.joints[j].motor_position_rad)
    HYBRIDARM_CMP(sensors.joints[j].motor_position_valid)
  }
#undef HYBRIDARM_CMP
#undef HYBRIDARM_CMPD
  return "";
}

/// Waits for `done()` up to `timeout`, polling; no fixed sleep decides a test.
template <typename F>
bool waitFor(F done, std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

}  // namespace hybridarm::test
