#include "core/safety/sensor_monitor.h"

#include <algorithm>
#include <cmath>

namespace hybridarm::core {
namespace {

// Caps the periods between two frames so that a very long gap cannot widen the jump thresholds
// without bound; such a gap is a watchdog or timing fault of its own.
constexpr std::uint64_t kMaxPeriodsBetweenFrames = 100;

bool validDriveState(DriveState s) {
  return static_cast<std::uint8_t>(s) <= static_cast<std::uint8_t>(DriveState::kFault);
}

}  // namespace

SensorMonitor::SensorMonitor(const PlausibilityLimits& limits, const JointGeometry& geometry,
                             double velocity_cutoff_hz, double period_s, std::size_t joint_index)
    : limits_(limits),
      q_min_rad_(geometry.range_min_rad - limits.angle_margin_rad),
      q_max_rad_(geometry.range_max_rad + limits.angle_margin_rad),
      period_s_(period_s),
      joint_(joint_index),
      velocity_(velocity_cutoff_hz, period_s) {}

void SensorMonitor::flag(FaultCode code, SensorChannel channel) noexcept {
  const std::uint32_t bit = faultBit(code);
  // Report the channel of the highest-priority condition: a lower bit is a higher priority.
  if (a_.conditions == 0 || bit < (a_.conditions & (~a_.conditions + 1))) a_.channel = channel;
  a_.conditions |= bit;
}

const SensorAssessment& SensorMonitor::assess(const CycleInput& in, bool motor_commanded) noexcept {
  a_.conditions = 0;
  a_.channel = SensorChannel::kNone;
  a_.fresh = false;
  if (in.read_status == ExchangeStatus::kMissed || in.read_status == ExchangeStatus::kFault) {
    // No new frame: the watchdog counts the exchange; a frozen verdict stands until data changes.
    if (frozen_) flag(FaultCode::kSensorFrozen, SensorChannel::kAngle);
    return a_;
  }
  const SensorFrame* f = in.sensors;
  if (f == nullptr || f->joint_count <= joint_) {
    flag(FaultCode::kSensorInvalid, SensorChannel::kJointMissing);
    a_.plausible = false;
    plausible_frames_ = 0;
    return a_;
  }
  const JointSensors& s = f->joints[joint_];
  if (has_previous_ && f->sequence <= previous_sequence_) {
    ++stale_total_;
    if (++stale_run_ >= limits_.stale_cycles)
      flag(FaultCode::kSensorStale, SensorChannel::kSequence);
    if (frozen_) flag(FaultCode::kSensorFrozen, SensorChannel::kAngle);
    if (a_.conditions != 0) {
      a_.plausible = false;
      plausible_frames_ = 0;
    }
    return a_;
  }
  stale_run_ = 0;
  a_.fresh = true;
  const std::uint64_t periods =
      has_previous_ ? std::min(f->sequence - previous_sequence_, kMaxPeriodsBetweenFrames) : 1;
  if (checkFinite(s)) {
    checkRange(s);
    if (has_previous_) checkJumps(s, periods);
    checkFrozen(s, motor_commanded);
    if ((a_.conditions &
         (faultBit(FaultCode::kSensorOutOfRange) | faultBit(FaultCode::kSensorJump))) == 0) {
      velocity_.update(s.q_rad, has_previous_ ? periods : 0);
      a_.q_rad = s.q_rad;
      a_.pa_kpa = s.pa_kpa;
      a_.pb_kpa = s.pb_kpa;
    } else {
      velocity_.rebase(s.q_rad);
    }
    has_previous_ = true;
    previous_sequence_ = f->sequence;
    previous_q_rad_ = s.q_rad;
    previous_pa_kpa_ = s.pa_kpa;
    previous_pb_kpa_ = s.pb_kpa;
  }
  a_.qd_rad_s = velocity_.velocityRadS();
  a_.plausible = a_.conditions == 0 && velocity_.valid();
  plausible_frames_ = a_.conditions == 0 ? plausible_frames_ + 1 : 0;
  return a_;
}

bool SensorMonitor::checkFinite(const JointSensors& s) noexcept {
  if (!std::isfinite(s.q_rad)) flag(FaultCode::kSensorInvalid, SensorChannel::kAngle);
  if (!std::isfinite(s.pa_kpa)) flag(FaultCode::kSensorInvalid, SensorChannel::kPressureA);
  if (!std::isfinite(s.pb_kpa)) flag(FaultCode::kSensorInvalid, SensorChannel::kPressureB);
  if (!std::isfinite(s.motor_torque_actual_nm) || !std::isfinite(s.motor_velocity_rad_s) ||
      !validDriveState(s.drive_state)) {
    flag(FaultCode::kSensorInvalid, SensorChannel::kDrive);
  }
  return a_.conditions == 0;
}

void SensorMonitor::checkRange(const JointSensors& s) noexcept {
  if (s.q_rad < q_min_rad_ || s.q_rad > q_max_rad_)
    flag(FaultCode::kSensorOutOfRange, SensorChannel::kAngle);
  const auto outside = [this](double p) {
    return p < limits_.pressure_min_kpa || p > limits_.pressure_max_kpa;
  };
  if (outside(s.pa_kpa)) flag(FaultCode::kSensorOutOfRange, SensorChannel::kPressureA);
  if (outside(s.pb_kpa)) flag(FaultCode::kSensorOutOfRange, SensorChannel::kPressureB);
}

void SensorMonitor::checkJumps(const JointSensors& s, std::uint64_t periods) noexcept {
  const double dt_s = static_cast<double>(periods) * period_s_;
  if (std::abs(s.q_rad - previous_q_rad_) > limits_.max_angle_rate_rad_s * dt_s) {
    flag(FaultCode::kSensorJump, SensorChannel::kAngle);
  }
  const double max_dp_kpa = limits_.max_pressure_rate_kpa_s * dt_s;
  if (std::abs(s.pa_kpa - previous_pa_kpa_) > max_dp_kpa)
    flag(FaultCode::kSensorJump, SensorChannel::kPressureA);
  if (std::abs(s.pb_kpa - previous_pb_kpa_) > max_dp_kpa)
    flag(FaultCode::kSensorJump, SensorChannel::kPressureB);
}

void SensorMonitor::checkFrozen(const JointSensors& s, bool motor_commanded) noexcept {
  // Bit-identical, not "close": a live sensor's noise and quantisation change at least one of
  // three readings within N frames; a frozen link repeats the same bytes.
  const bool same = has_previous_ && s.q_rad == previous_q_rad_ && s.pa_kpa == previous_pa_kpa_ &&
                    s.pb_kpa == previous_pb_kpa_;
  if (!same) {
    frozen_run_ = 0;
    frozen_ = false;
  } else if (motor_commanded) {
    if (++frozen_run_ >= limits_.frozen_cycles) frozen_ = true;
  } else {
    frozen_run_ = 0;
  }
  if (frozen_) flag(FaultCode::kSensorFrozen, SensorChannel::kAngle);
}

}  // namespace hybridarm::core
