#include "core/store/testing/synthetic_telemetry.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>

namespace hybridarm::core::testing {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kEncoderLsbRad = kTwoPi / 131072.0;  // 2^17 counts per turn
constexpr double kPressureLsbKpa = 0.25;
constexpr double kPressureNoiseKpa = 0.3;
constexpr double kDriveTorqueLsbNm = 0.128e-3;            // 1/1000 of the rated torque
constexpr double kDriveVelocityLsb = kTwoPi / 60;         // 1 rpm
constexpr double kMotorEncoderLsbRad = kTwoPi / 16384.0;  // 4096 counts x 4
constexpr double kGearRatio = 50.0;
constexpr double kLeverM = 0.012;

std::uint64_t splitmix64(std::uint64_t x) noexcept {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30U)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27U)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31U);
}

double quantise(double v, double lsb) noexcept { return std::round(v / lsb) * lsb; }

}  // namespace

// A standard normal variate from (seed, cycle, stream) alone, by Box-Muller on two hashes.
double SyntheticTelemetry::noise(std::uint64_t cycle, std::uint64_t stream) const noexcept {
  const std::uint64_t h1 = splitmix64(options_.seed ^ splitmix64(cycle * 16 + stream));
  const std::uint64_t h2 = splitmix64(h1);
  const double u1 = (static_cast<double>(h1 >> 11U) + 1.0) * 0x1.0p-53;
  const double u2 = static_cast<double>(h2 >> 11U) * 0x1.0p-53;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);
}

TelemetrySample SyntheticTelemetry::sample(std::uint64_t cycle) const noexcept {
  TelemetrySample s{};
  const auto period_ns = static_cast<std::int64_t>(std::llround(1e9 / options_.rate_hz));
  // A slowly wandering time base keeps the motion from repeating bit for bit, as a patient's
  // would: a compressor must not get credit for finding the same period twice.
  const double t_loop = static_cast<double>(cycle) / options_.rate_hz;
  const double t = t_loop + 0.3 * std::sin(kTwoPi * 0.0137 * t_loop);
  const std::size_t joints = std::clamp<std::size_t>(options_.joints, 1, kMaxJoints);
  s.cycle = cycle;
  s.loop_time_ns = static_cast<std::int64_t>(cycle) * period_ns;
  s.plant_time_ns = s.loop_time_ns;
  s.wake_latency_ns = 20'000 + static_cast<std::int64_t>(std::abs(noise(cycle, 0)) * 6'000.0);
  s.compute_ns = 14'000 + static_cast<std::int64_t>(std::abs(noise(cycle, 1)) * 2'000.0);
  s.sensors.timestamp_ns = s.plant_time_ns;
  s.sensors.sequence = cycle;
  s.sensors.joint_count = joints;
  s.sensors.truth_valid = options_.truth;
  s.command.sequence = cycle;
  s.command.joint_count = joints;
  s.outputs.supervisor_state = SupervisorState::kRunning;
  for (std::size_t j = 0; j < joints; ++j) fillJoint(s, j, cycle, t);
  return s;
}

void SyntheticTelemetry::fillJoint(TelemetrySample& s, std::size_t j, std::uint64_t cycle,
                                   double t) const noexcept {
  const double phase = 0.7 * static_cast<double>(j);
  const double w = kTwoPi * 0.25;
  const double q = 0.6 * std::sin(w * t + phase) + 0.3 + 0.05 * std::sin(kTwoPi * 1.1 * t);
  const double qd =
      0.6 * w * std::cos(w * t + phase) + 0.05 * kTwoPi * 1.1 * std::cos(kTwoPi * 1.1 * t);
  const double qdd = -0.6 * w * w * std::sin(w * t + phase);
  const double pa = 250.0 + 80.0 * std::sin(w * t + phase + 0.5);
  const double pb = 250.0 - 80.0 * std::sin(w * t + phase + 0.5);
  const double pa_read =
      quantise(pa + kPressureNoiseKpa * noise(cycle, 2 + 3 * j), kPressureLsbKpa);
  const double pb_read =
      quantise(pb + kPressureNoiseKpa * noise(cycle, 3 + 3 * j), kPressureLsbKpa);
  const double qr = 1.9 * std::sin(q - 0.2) + 0.05 * qdd + 0.3 * qd;
  const double qp = (pb_read - pa_read) * kLeverM;
  const double qe = qr - qp;
  const double qm = qe / (kGearRatio * 0.9);
  const double motor_torque = qm * (1.0 - std::exp(-1.0 - t));

  JointSensors& js = s.sensors.joints[j];
  js.q_rad = quantise(q, kEncoderLsbRad);
  js.pa_kpa = pa_read;
  js.pb_kpa = pb_read;
  js.motor_torque_actual_nm = quantise(motor_torque, kDriveTorqueLsbNm);
  js.motor_velocity_rad_s = quantise(qd * kGearRatio, kDriveVelocityLsb);
  js.motor_position_rad = quantise(q * kGearRatio, kMotorEncoderLsbRad);
  js.motor_position_valid = true;
  js.drive_state = DriveState::kEnabled;
  if (options_.truth) {
    JointTruth& jt = s.sensors.truth[j];
    jt.q_rad = q;
    jt.qd_rad_s = qd;
    jt.qdd_rad_s2 = qdd;
    jt.pa_kpa = pa;
    jt.pb_kpa = pb;
    jt.motor_torque_nm = motor_torque;
    jt.interaction_torque_nm = 0.4 * std::sin(w * t + 0.9) + 0.02 * std::sin(kTwoPi * 3.0 * t);
    jt.pneumatic_torque_nm = (pb - pa) * kLeverM;
  }
  JointCommand& jc = s.command.joints[j];
  jc.enable = true;
  jc.motor_torque_nm = qm;
  const double valve = 0.004 * (250.0 + 80.0 * std::sin(w * t + phase + 0.52) - pa_read);
  jc.bundle_a.inlet_opening = std::clamp(valve, 0.0, 1.0);
  jc.bundle_a.exhaust_opening = std::clamp(-valve, 0.0, 1.0);
  jc.bundle_b.inlet_opening = std::clamp(-valve, 0.0, 1.0);
  jc.bundle_b.exhaust_opening = std::clamp(valve, 0.0, 1.0);
  JointControllerOutputs& jo = s.outputs.joints[j];
  jo.target_q_rad = 0.6 * std::sin(w * t + phase) + 0.3;
  jo.qr_nm = qr;
  jo.qp_nm = qp;
  jo.qe_nm = qe;
  jo.qm_nm = qm;
  jo.qh_estimate_nm = qe - 0.1 * qd;
  jo.phase = qd >= 0.0 ? 1 : 2;
}

namespace {

/// Joint j of randomSample(): every field random.
void randomJoint(std::mt19937_64& rng, TelemetrySample& s, std::size_t j) noexcept {
  auto bits = [&] { return std::bit_cast<double>(rng()); };
  auto flag = [&] { return (rng() & 1U) != 0; };
  auto pick = [&](unsigned n) { return static_cast<std::uint8_t>(rng() % n); };
  JointSensors& js = s.sensors.joints[j];
  js.q_rad = bits();
  js.pa_kpa = bits();
  js.pb_kpa = bits();
  js.motor_torque_actual_nm = bits();
  js.motor_velocity_rad_s = bits();
  js.drive_state = static_cast<DriveState>(pick(4));
  js.drive_error_code = static_cast<std::uint32_t>(rng());
  js.motor_position_rad = bits();
  js.motor_position_valid = flag();
  JointTruth& jt = s.sensors.truth[j];
  jt.q_rad = bits();
  jt.qd_rad_s = bits();
  jt.qdd_rad_s2 = bits();
  jt.pa_kpa = bits();
  jt.pb_kpa = bits();
  jt.motor_torque_nm = bits();
  jt.interaction_torque_nm = bits();
  jt.pneumatic_torque_nm = bits();
  JointCommand& jc = s.command.joints[j];
  jc.enable = flag();
  jc.motor_torque_nm = bits();
  for (BundleCommand* b : {&jc.bundle_a, &jc.bundle_b}) {
    b->mode = static_cast<BundleCommandMode>(pick(2));
    b->inlet_opening = bits();
    b->exhaust_opening = bits();
    b->pressure_setpoint_kpa = bits();
  }
  JointControllerOutputs& jo = s.outputs.joints[j];
  jo.target_q_rad = bits();
  jo.qr_nm = bits();
  jo.qp_nm = bits();
  jo.qe_nm = bits();
  jo.qm_nm = bits();
  jo.qh_estimate_nm = bits();
  jo.phase = static_cast<std::uint32_t>(rng());
}

}  // namespace

TelemetrySample randomSample(std::mt19937_64& rng, std::size_t joints) noexcept {
  auto flag = [&] { return (rng() & 1U) != 0; };
  auto pick = [&](unsigned n) { return static_cast<std::uint8_t>(rng() % n); };
  TelemetrySample s{};
  s.cycle = rng();
  s.loop_time_ns = static_cast<std::int64_t>(rng());
  s.plant_time_ns = static_cast<std::int64_t>(rng());
  s.wake_latency_ns = static_cast<std::int64_t>(rng());
  s.compute_ns = static_cast<std::int64_t>(rng());
  s.missed_deadlines = static_cast<std::uint32_t>(rng());
  s.overrun = flag();
  s.emergency_stop = flag();
  s.read_status = static_cast<ExchangeStatus>(pick(4));
  s.write_status = static_cast<ExchangeStatus>(pick(4));
  s.sensors.timestamp_ns = static_cast<std::int64_t>(rng());
  s.sensors.sequence = rng();
  s.sensors.joint_count = static_cast<std::size_t>(rng());
  s.sensors.truth_valid = flag();
  s.sensors.emergency_stop_contact = flag();
  s.command.sequence = rng();
  s.command.joint_count = static_cast<std::size_t>(rng());
  // Any byte: the codec must keep whatever a damaged or future handler puts into the field.
  s.outputs.supervisor_state = static_cast<SupervisorState>(rng() & 0xFFU);
  s.outputs.fault = static_cast<FaultCode>(rng() & 0xFFU);
  s.outputs.active_limits = static_cast<std::uint32_t>(rng());
  for (std::size_t j = 0; j < std::min(joints, kMaxJoints); ++j) randomJoint(rng, s, j);
  return s;
}

}  // namespace hybridarm::core::testing
