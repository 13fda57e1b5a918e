#include "core/safety/safe_state_sequencer.h"

#include <cmath>

namespace hybridarm::core {
namespace {

BundleCommand closedValves() { return {BundleCommandMode::kValves, 0.0, 0.0, 0.0}; }

std::uint64_t cyclesOf(double seconds, double period_s) {
  return static_cast<std::uint64_t>(std::llround(seconds / period_s));
}

}  // namespace

SafeStateSequencer::SafeStateSequencer(const SafeStateParams& params, double motor_peak_nm,
                                       double period_s) noexcept
    : params_(params),
      slew_nm_(motor_peak_nm * period_s / params.ramp_time_s),
      hold_cycles_(cyclesOf(params.hold_time_s, period_s)),
      brake_max_cycles_(cyclesOf(params.brake_time_s, period_s)),
      still_needed_cycles_(cyclesOf(params.still_time_s, period_s)) {}

void SafeStateSequencer::engage(SafeStateGoal goal, double torque_nm, StopKind kind) noexcept {
  goal_ = goal;
  held_cycles_ = 0;
  if (kind == StopKind::kCut) {
    cutMotor();
    return;
  }
  if (phase_ == SafeStatePhase::kInactive) {
    torque_nm_ = std::isfinite(torque_nm) ? torque_nm : 0.0;
    braked_cycles_ = 0;
    still_cycles_ = 0;
    phase_ = kind == StopKind::kBrake ? SafeStatePhase::kBrake : SafeStatePhase::kRamp;
  } else if (kind == StopKind::kRamp && phase_ == SafeStatePhase::kBrake) {
    phase_ = SafeStatePhase::kRamp;  // the brake lost its velocity source
  } else if (phase_ == SafeStatePhase::kVent && goal == SafeStateGoal::kHold) {
    phase_ = SafeStatePhase::kHold;
  }
  // A vent in progress goes on: a new fault does not close the exhausts again.
}

void SafeStateSequencer::setGoal(SafeStateGoal goal) noexcept {
  if (goal == goal_) return;
  goal_ = goal;
  held_cycles_ = 0;
  if (goal == SafeStateGoal::kHold && phase_ == SafeStatePhase::kVent)
    phase_ = SafeStatePhase::kHold;
}

void SafeStateSequencer::cutMotor() noexcept {
  torque_nm_ = 0.0;
  if (!motorOff()) phase_ = SafeStatePhase::kHold;
}

void SafeStateSequencer::release() noexcept {
  phase_ = SafeStatePhase::kInactive;
  torque_nm_ = 0.0;
  held_cycles_ = 0;
  braked_cycles_ = 0;
}

void SafeStateSequencer::stepBrake(const BrakeDemand& brake) noexcept {
  // A joint already at rest is not braked: replacing the last torque, which may hold part of the
  // load, by a damper's zero would be a jolt. The ramp takes that torque out instead.
  const bool at_rest_from_start = braked_cycles_ == 0 && brake.stopped;
  // A moment of rest is not enough later on: at the turning point of a swing the joint is still
  // too. It must stay still while the damper lets it settle on the balance the held air gives it.
  still_cycles_ = brake.stopped ? still_cycles_ + 1 : 0;
  const bool settled = brake.stopped && still_cycles_ > still_needed_cycles_;
  if (brake.available && !at_rest_from_start && !settled && braked_cycles_ < brake_max_cycles_) {
    ++braked_cycles_;
    torque_nm_ = brake.torque_nm;
    return;
  }
  // At rest, settled, out of time or without a velocity: the ramp takes the last torque to zero.
  phase_ = SafeStatePhase::kRamp;
  stepRamp();
}

void SafeStateSequencer::stepRamp() noexcept {
  // A relative tolerance keeps the ramp from taking one more step for a rounding residue.
  if (std::abs(torque_nm_) <= slew_nm_ * (1.0 + 1e-9)) {
    // The last step of the ramp is the drive's disable: zero torque with the power stage off.
    torque_nm_ = 0.0;
    phase_ = SafeStatePhase::kHold;
  } else {
    torque_nm_ -= std::copysign(slew_nm_, torque_nm_);
  }
}

bool SafeStateSequencer::step(JointCommand& out, const BrakeDemand& brake) noexcept {
  const SafeStatePhase before = phase_;
  if (phase_ == SafeStatePhase::kInactive) phase_ = SafeStatePhase::kHold;
  if (phase_ == SafeStatePhase::kBrake) {
    stepBrake(brake);
  } else if (phase_ == SafeStatePhase::kRamp) {
    stepRamp();
  } else if (phase_ == SafeStatePhase::kHold && goal_ == SafeStateGoal::kVent) {
    if (held_cycles_ >= hold_cycles_) {
      phase_ = SafeStatePhase::kVent;
    } else {
      ++held_cycles_;
    }
  }
  out.enable = !motorOff();
  out.motor_torque_nm = out.enable ? torque_nm_ : 0.0;
  out.bundle_a = closedValves();
  out.bundle_b = closedValves();
  if (phase_ == SafeStatePhase::kVent) {
    out.bundle_a.exhaust_opening = params_.vent_exhaust_opening;
    out.bundle_b.exhaust_opening = params_.vent_exhaust_opening;
  }
  return phase_ != before;
}

}  // namespace hybridarm::core
