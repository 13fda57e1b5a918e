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

bool demandsPressureChange(const BundleCommand& b, double p_kpa, double max_kpa) noexcept {
  switch (b.mode) {
    case BundleCommandMode::kValves: {
      const double net = b.inlet_opening - b.exhaust_opening;
      return (net >= kFrozenValveOpening && p_kpa < max_kpa - kFrozenPressureDemandKpa) ||
             (-net >= kFrozenValveOpening && p_kpa > kFrozenPressureDemandKpa);
    }
    case BundleCommandMode::kPressureSetpoint:
      return std::abs(b.pressure_setpoint_kpa - p_kpa) >= kFrozenPressureDemandKpa;
  }
  return false;
}

SensorMonitor::SensorMonitor(const PlausibilityLimits& limits, const PressureLimits& pressure,
                             const JointGeometry& geometry, double velocity_cutoff_hz,
                             double period_s, std::size_t joint_index)
    : limits_(limits),
      max_a_kpa_(pressure.max_a_kpa),
      max_b_kpa_(pressure.max_b_kpa),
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

const SensorAssessment& SensorMonitor::assess(const CycleInput& in, bool motor_commanded,
                                              const JointCommand& sent) noexcept {
  a_.conditions = 0;
  a_.channel = SensorChannel::kNone;
  a_.fresh = false;
  if (in.read_status == ExchangeStatus::kMissed || in.read_status == ExchangeStatus::kFault) {
    // No new frame: the watchdog counts the exchange; a frozen verdict stands until data changes.
    flagStickyFrozen();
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
    flagStickyFrozen();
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
    checkPressuresFrozen(s, sent);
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

void SensorMonitor::checkPressuresFrozen(const JointSensors& s, const JointCommand& sent) noexcept {
  // Per channel (#16): the frame rule above needs all three readings stuck, so a pressure sensor
  // whose link or ADC froze alone went unseen while the angle moved.
  watchPressure(s.pa_kpa, previous_pa_kpa_, sent.bundle_a, max_a_kpa_, freeze_a_);
  watchPressure(s.pb_kpa, previous_pb_kpa_, sent.bundle_b, max_b_kpa_, freeze_b_);
  if (freeze_a_.frozen) flag(FaultCode::kSensorFrozen, SensorChannel::kPressureA);
  if (freeze_b_.frozen) flag(FaultCode::kSensorFrozen, SensorChannel::kPressureB);
}

void SensorMonitor::watchPressure(double p_kpa, double previous_kpa, const BundleCommand& b,
                                  double max_kpa, PressureFreeze& f) noexcept {
  if (!has_previous_ || p_kpa != previous_kpa) {
    f = {};
    return;
  }
  // Frames without a demand neither count nor end the run: a pressure loop pulses its valves.
  if (demandsPressureChange(b, p_kpa, max_kpa) && ++f.demanded >= limits_.frozen_cycles)
    f.frozen = true;
}

void SensorMonitor::flagStickyFrozen() noexcept {
  if (frozen_) flag(FaultCode::kSensorFrozen, SensorChannel::kAngle);
  if (freeze_a_.frozen) flag(FaultCode::kSensorFrozen, SensorChannel::kPressureA);
  if (freeze_b_.frozen) flag(FaultCode::kSensorFrozen, SensorChannel::kPressureB);
}

}  // namespace hybridarm::core
