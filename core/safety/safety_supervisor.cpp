#include "core/safety/safety_supervisor.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hybridarm::core {
namespace {

// Which conditions trip in which states (docs/safety.md "State machine"): the motion rules
// only while the device drives (a therapist may move a disabled arm by hand), the controller's
// command only while it is used.
// The operator's lease too: a screen that stops while nothing moves harms no one.
constexpr std::uint32_t kMotionConditions =
    faultBit(FaultCode::kJointHardLimit) | faultBit(FaultCode::kJointOverspeed) |
    faultBit(FaultCode::kOperatorLease) | faultBit(FaultCode::kPositionDisagreement);
// The controller's command, rule 16 (a bundle that does not hold) and the interaction reflex
// judge the controller's work: only while it drives.
constexpr std::uint32_t kControllerCondition = faultBit(FaultCode::kControllerOutput) |
                                               faultBit(FaultCode::kPneumaticHold) |
                                               faultBit(FaultCode::kInteractionTorque);
constexpr std::uint32_t kAlwaysConditions =
    ((1U << kFaultCodeCount) - 2U) & ~kMotionConditions & ~kControllerCondition;
constexpr std::uint32_t kCutConditions =
    faultBit(FaultCode::kDriveFault) | faultBit(FaultCode::kDriveNotFollowing);

constexpr std::uint8_t requestBit(SupervisorRequest r) {
  return static_cast<std::uint8_t>(1U << static_cast<unsigned>(r));
}

bool isPassive(const JointCommand& c) {
  const auto closed = [](const BundleCommand& b) {
    return b.mode == BundleCommandMode::kValves && b.inlet_opening == 0.0 &&
           b.exhaust_opening == 0.0;
  };
  return !c.enable && c.motor_torque_nm == 0.0 && closed(c.bundle_a) && closed(c.bundle_b);
}

double checkedPeriod(double period_s) {
  if (!(std::isfinite(period_s) && period_s > 0.0 && period_s <= 0.1)) {
    throw std::invalid_argument("SafetySupervisor: period_s = " + std::to_string(period_s) +
                                " must be in (0, 0.1]");
  }
  return period_s;
}

std::size_t checkedJoint(std::size_t joint) {
  if (joint >= kMaxJoints) {
    throw std::invalid_argument("SafetySupervisor: joint_index = " + std::to_string(joint) +
                                " must be < " + std::to_string(kMaxJoints));
  }
  return joint;
}

const SafetyLimits& checkedLimits(const SafetyLimits& limits, const JointProfile& joint) {
  validateForJoint(limits, joint);
  return limits;
}

}  // namespace

SafetySupervisor::SafetySupervisor(const JointProfile& joint, const SafetyLimits& limits,
                                   double period_s, std::size_t joint_index)
    : limits_(checkedLimits(limits, joint)),
      joint_(checkedJoint(joint_index)),
      sensors_(limits.plausibility, limits.pressure, joint.params.geometry,
               limits.velocity.filter_cutoff_hz, checkedPeriod(period_s), joint_index),
      exchange_(limits.watchdog, period_s),
      drive_(limits.torque.motor_peak_nm, limits.torque.drive_follow_margin_nm,
             limits.torque.drive_follow_cycles),
      thermal_(limits.torque.motor_nominal_nm, limits.torque.motor_peak_nm,
               limits.torque.motor_peak_duration_s, limits.torque.thermal_release_fraction,
               period_s),
      limiter_(limits, joint.params.drive_train),
      gear_ratio_(joint.params.drive_train.gearRatio()),
      safe_(limits.safe_state, limits.torque.motor_peak_nm, period_s),
      hold_(limits.pneumatic_hold, period_s),
      interaction_(limits.interaction, period_s),
      encoders_(joint.params.drive_train.gearRatio(),
                limits.plausibility.position_disagreement_rad) {
  status_.phase = safe_.phase();
}

void SafetySupervisor::request(SupervisorRequest r) noexcept {
  if (r != SupervisorRequest::kNone) pending_ = static_cast<std::uint8_t>(pending_ | requestBit(r));
}

void SafetySupervisor::observeInteraction(double qh_estimate_nm, double push_nm,
                                          bool tracking) noexcept {
  observed_qh_nm_ = qh_estimate_nm;
  observed_push_nm_ = push_nm;
  observed_tracking_ = tracking;
  observed_ = true;
}

void SafetySupervisor::apply(const CycleInput& in, CommandFrame& cmd) noexcept {
  status_.cycle = in.cycle;
  status_.events_this_cycle = 0;
  const std::uint32_t conditions = evaluate(in, cmd);
  status_.conditions = conditions;
  trip(conditions);
  processRequests(conditions);
  command(cmd);
  finishCycle(cmd.joints[joint_]);
}

std::uint32_t SafetySupervisor::evaluate(const CycleInput& in, const CommandFrame& cmd) noexcept {
  // The loop's flag (the GUI, the keys) or the device's own contact (#16): either is the e-stop,
  // and a reset needs both released. A frame that did not arrive keeps the last contact known.
  const bool contact = in.sensors != nullptr && in.sensors->emergency_stop_contact;
  std::uint32_t c = (in.emergency_stop || contact) ? faultBit(FaultCode::kEmergencyStop) : 0U;
  c |= exchange_.assess(in, status_.counters);
  const bool commanded =
      sent_enable_ && std::abs(sent_torque_nm_) >= limits_.plausibility.frozen_torque_nm;
  const SensorAssessment& a = sensors_.assess(in, commanded, sent_);
  c |= a.conditions;
  status_.counters.stale_frames = sensors_.staleFrames();
  const bool new_data =
      in.sensors != nullptr && in.sensors->joint_count > joint_ &&
      (in.read_status == ExchangeStatus::kOk || in.read_status == ExchangeStatus::kLate);
  drive_velocity_fresh_ = false;
  if (new_data) {
    const JointSensors& s = in.sensors->joints[joint_];
    drive_velocity_fresh_ =
        a.fresh && std::isfinite(s.motor_velocity_rad_s) && s.drive_state != DriveState::kFault;
    drive_velocity_rad_s_ = drive_velocity_fresh_ ? s.motor_velocity_rad_s / gear_ratio_ : 0.0;
    drive_detail_ = 0;
    c |= drive_.assess(s, sent_enable_, drive_detail_);
    if (a.fresh && encoders_.assess(s)) c |= faultBit(FaultCode::kPositionDisagreement);
    if (std::isfinite(s.pa_kpa)) raw_pa_kpa_ = s.pa_kpa;
    if (std::isfinite(s.pb_kpa)) raw_pb_kpa_ = s.pb_kpa;
    measured_torque_nm_ = std::isfinite(s.motor_torque_actual_nm) ? s.motor_torque_actual_nm : 0.0;
  }
  const PressureLimits& p = limits_.pressure;
  if (raw_pa_kpa_ > p.max_a_kpa + p.fault_margin_kpa ||
      raw_pb_kpa_ > p.max_b_kpa + p.fault_margin_kpa) {
    c |= faultBit(FaultCode::kOverPressure);
  }
  if (a.q_rad < limits_.range.hard_min_rad || a.q_rad > limits_.range.hard_max_rad) {
    c |= faultBit(FaultCode::kJointHardLimit);
  }
  if (std::abs(a.qd_rad_s) > limits_.velocity.fault_rad_s)
    c |= faultBit(FaultCode::kJointOverspeed);
  if (state_ == SupervisorState::kRunning) {
    const bool present = cmd.joint_count > joint_;
    if (present && !commandWellFormed(cmd.joints[joint_])) {
      c |= faultBit(FaultCode::kControllerOutput);
    }
  }
  // Rule 16 on the valves as they were last sent (after the walls' and limits' overrides: what the
  // air did), judged on fresh readings only (a frame that did not come starts afresh; the
  // watchdog judges those) and not while the supervisor itself relieves a bundle.
  const std::uint32_t bundle = hold_.assess(
      state_ == SupervisorState::kRunning && a.fresh && !sent_relief_, a.qd_rad_s, sent_);
  if (bundle != 0) {
    hold_detail_ = bundle;
    c |= faultBit(FaultCode::kPneumaticHold);
  }
  c |= assessInteraction(in.read_status);
  if (lease_expired_) c |= faultBit(FaultCode::kOperatorLease);
  return c;
}

std::uint32_t SafetySupervisor::assessInteraction(ExchangeStatus read_status) noexcept {
  // A late or missed frame is not a sample of the patient's torque: the estimate's derivatives
  // jump when the frames resume, so the reflex holds its filter for a settling time (the watchdog
  // judges the exchange itself).
  const bool sample_ok = observed_ && read_status == ExchangeStatus::kOk;
  const std::uint32_t walls =
      limitBit(SafetyLimit::kSoftWallLower) | limitBit(SafetyLimit::kSoftWallUpper);
  const bool wall_acting = (status_.active_limits & walls) != 0;  // last cycle's
  const InteractionAssessment ia = interaction_.assess(
      {observed_qh_nm_, observed_push_nm_, observed_tracking_, sample_ok, wall_acting},
      state_ == SupervisorState::kRunning);
  observed_qh_nm_ = 0.0;  // what the controller does not report again next cycle is not judged
  observed_push_nm_ = 0.0;
  observed_tracking_ = false;
  observed_ = false;
  return ia.stop ? faultBit(FaultCode::kInteractionTorque) : 0U;
}

void SafetySupervisor::trip(std::uint32_t conditions) noexcept {
  const bool driving = state_ == SupervisorState::kRunning || state_ == SupervisorState::kStopping;
  std::uint32_t t = conditions & kAlwaysConditions;
  if (driving) t |= conditions & kMotionConditions;
  if (state_ == SupervisorState::kRunning) t |= conditions & kControllerCondition;
  if (t == 0) return;
  const std::uint32_t cut_mask =
      kCutConditions | (limits_.safe_state.emergency_stop == EmergencyStopReaction::kCutMotor
                            ? faultBit(FaultCode::kEmergencyStop)
                            : 0U);
  const bool cut = (t & cut_mask) != 0;
  if (state_ == SupervisorState::kFault) {
    // Latched already; a cause that needs the motor off (an e-stop so configured, an untrusted
    // drive) still cuts it during the brake or the ramp.
    if (cut) safe_.cutMotor();
    return;
  }
  const FaultCode code = firstFault(t);
  // The interaction fault ramps without the brake: the patient moves the arm, and a damper would
  // push back on them.
  const StopKind kind = cut                                     ? StopKind::kCut
                        : code == FaultCode::kInteractionTorque ? StopKind::kRamp
                                                                : StopKind::kBrake;
  safe_.engage(SafeStateGoal::kVent, sent_torque_nm_, kind);
  status_.fault = code;
  status_.fault_detail = detailFor(code);
  status_.fault_conditions = t;
  ++status_.counters.faults;
  SupervisorEvent e;
  e.kind = SupervisorEventKind::kFaultLatched;
  e.from = state_;
  e.to = SupervisorState::kFault;
  e.fault = code;
  e.limits = t;
  e.detail = status_.fault_detail;
  postEvent(e);
  changeState(SupervisorState::kFault, SupervisorRequest::kNone);
}

std::uint32_t SafetySupervisor::detailFor(FaultCode code) const noexcept {
  if (code == FaultCode::kDriveFault) return drive_detail_;
  if (code == FaultCode::kPneumaticHold) return hold_detail_;
  if ((sensors_.last().conditions & faultBit(code)) != 0)
    return static_cast<std::uint32_t>(sensors_.last().channel);
  return 0;
}

void SafetySupervisor::processRequests(std::uint32_t conditions) noexcept {
  const std::uint8_t p = pending_;
  pending_ = 0;
  const auto has = [p](SupervisorRequest r) { return (p & requestBit(r)) != 0; };
  const std::uint32_t blocking = conditions & kAlwaysConditions;
  if (has(SupervisorRequest::kStop) && state_ == SupervisorState::kRunning) {
    safe_.engage(SafeStateGoal::kHold, sent_torque_nm_, StopKind::kBrake);
    changeState(SupervisorState::kStopping, SupervisorRequest::kStop);
  }
  if (has(SupervisorRequest::kDisarm)) {
    if (state_ == SupervisorState::kReady) {
      safe_.setGoal(SafeStateGoal::kVent);
      changeState(SupervisorState::kDisabled, SupervisorRequest::kDisarm);
    } else if (state_ != SupervisorState::kDisabled) {
      reject(SupervisorRequest::kDisarm, RejectReason::kWrongState);
    }
  }
  if (has(SupervisorRequest::kReset)) acceptReset(blocking);
  if (has(SupervisorRequest::kArm)) acceptArm(blocking);
  if (has(SupervisorRequest::kStart)) {
    if (has(SupervisorRequest::kStop)) {
      reject(SupervisorRequest::kStart, RejectReason::kSupersededByStop);
    } else {
      acceptStart(conditions);
    }
  }
}

void SafetySupervisor::acceptReset(std::uint32_t blocking) noexcept {
  if (state_ != SupervisorState::kFault) {
    reject(SupervisorRequest::kReset, RejectReason::kWrongState);
  } else if (blocking != 0) {
    reject(SupervisorRequest::kReset, RejectReason::kConditionActive, firstFault(blocking));
  } else {
    status_.fault = FaultCode::kNone;
    status_.fault_detail = 0;
    status_.fault_conditions = 0;
    safe_.setGoal(SafeStateGoal::kVent);
    changeState(SupervisorState::kDisabled, SupervisorRequest::kReset);
  }
}

bool SafetySupervisor::sensorsSettled() const noexcept {
  return sensors_.plausibleFrames() >= limits_.plausibility.arm_plausible_frames &&
         sensors_.last().plausible;
}

void SafetySupervisor::acceptArm(std::uint32_t blocking) noexcept {
  if (state_ != SupervisorState::kDisabled) {
    if (state_ != SupervisorState::kReady)
      reject(SupervisorRequest::kArm, RejectReason::kWrongState);
  } else if (blocking != 0) {
    reject(SupervisorRequest::kArm, RejectReason::kConditionActive, firstFault(blocking));
  } else if (!sensorsSettled()) {
    reject(SupervisorRequest::kArm, RejectReason::kSensorsNotSettled);
  } else {
    safe_.setGoal(SafeStateGoal::kHold);
    encoders_.rezero();  // the drive counts from its power-up; the arm may have moved since
    changeState(SupervisorState::kReady, SupervisorRequest::kArm);
  }
}

void SafetySupervisor::acceptStart(std::uint32_t conditions) noexcept {
  const SensorAssessment& a = sensors_.last();
  if (state_ == SupervisorState::kRunning) {
    interaction_.release();  // a resume after a yield; otherwise nothing to do
  } else if (state_ != SupervisorState::kReady) {
    reject(SupervisorRequest::kStart, RejectReason::kWrongState);
  } else if ((conditions & ~kMotionConditions) != 0) {
    reject(SupervisorRequest::kStart, RejectReason::kConditionActive,
           firstFault(conditions & ~kMotionConditions));
  } else if (!a.plausible) {
    reject(SupervisorRequest::kStart, RejectReason::kSensorsNotSettled);
  } else if ((conditions & faultBit(FaultCode::kJointHardLimit)) != 0) {
    reject(SupervisorRequest::kStart, RejectReason::kOutsideHardLimits, FaultCode::kJointHardLimit);
  } else if (std::abs(a.qd_rad_s) > limits_.velocity.limit_rad_s) {
    reject(SupervisorRequest::kStart, RejectReason::kTooFast, FaultCode::kJointOverspeed);
  } else {
    limiter_.beginRunning(a.q_rad);
    safe_.release();
    changeState(SupervisorState::kRunning, SupervisorRequest::kStart);
  }
}

void SafetySupervisor::command(CommandFrame& cmd) noexcept {
  std::uint32_t bits = 0;
  if (cmd.joint_count <= joint_) {
    for (std::size_t j = cmd.joint_count; j <= joint_; ++j) cmd.joints[j] = JointCommand{};
    cmd.joint_count = joint_ + 1;
  }
  for (std::size_t j = 0; j < cmd.joint_count && j < kMaxJoints; ++j) {
    if (j == joint_ || isPassive(cmd.joints[j])) continue;
    cmd.joints[j] = JointCommand{};
    bits |= limitBit(SafetyLimit::kUnsupervisedJoint);
  }
  JointCommand& jc = cmd.joints[joint_];
  if (state_ == SupervisorState::kRunning) {
    const SensorAssessment& a = sensors_.last();
    bits |= limiter_.limit({a.q_rad, a.qd_rad_s, a.pa_kpa, a.pb_kpa}, thermal_.limitNm(), jc);
    if (interaction_.yielding()) bits |= limitBit(SafetyLimit::kInteractionYield);
  } else {
    if (safe_.step(jc, brakeDemand())) {
      SupervisorEvent e;
      e.kind = SupervisorEventKind::kPhaseChanged;
      e.from = e.to = state_;
      e.detail = static_cast<std::uint32_t>(safe_.phase());
      postEvent(e);
    }
    if (state_ == SupervisorState::kStopping && safe_.motorOff()) {
      changeState(SupervisorState::kReady, SupervisorRequest::kNone);
    }
  }
  bits |= limiter_.relieve(raw_pa_kpa_, raw_pb_kpa_, jc);
  const std::uint32_t before = status_.active_limits;
  status_.active_limits = bits;
  if ((bits & ~before) != 0) {
    SupervisorEvent e;
    e.kind = SupervisorEventKind::kLimitEngaged;
    e.from = e.to = state_;
    e.limits = bits & ~before;
    postEvent(e);
  }
  if ((before & ~bits) != 0) {
    SupervisorEvent e;
    e.kind = SupervisorEventKind::kLimitReleased;
    e.from = e.to = state_;
    e.limits = before & ~bits;
    postEvent(e);
  }
}

BrakeDemand SafetySupervisor::brakeDemand() const noexcept {
  // The drive's own velocity first: collocated with the motor that brakes, and independent of the
  // joint sensor, so the brake works through an angle-sensor fault. Then the supervisor's estimate.
  BrakeDemand d;
  const SensorAssessment& a = sensors_.last();
  double qd_rad_s = 0.0;
  if (drive_velocity_fresh_) {
    qd_rad_s = drive_velocity_rad_s_;
  } else if (a.fresh && a.plausible) {
    qd_rad_s = a.qd_rad_s;
  } else {
    return d;
  }
  const SafeStateParams& p = limits_.safe_state;
  d.available = true;
  d.stopped = std::abs(qd_rad_s) < p.stopped_velocity_rad_s;
  d.torque_nm = limiter_.brakeTorque(qd_rad_s, p.brake_damping_nms_per_rad, thermal_.limitNm());
  return d;
}

void SafetySupervisor::finishCycle(const JointCommand& sent) noexcept {
  sent_enable_ = sent.enable;
  sent_torque_nm_ = sent.enable ? sent.motor_torque_nm : 0.0;
  sent_ = sent;
  sent_relief_ = (status_.active_limits & (limitBit(SafetyLimit::kPressureReliefA) |
                                           limitBit(SafetyLimit::kPressureReliefB))) != 0;
  // The budget heats with what the drive delivers; if that exceeds the command (a drive that does
  // not follow), the larger value counts.
  thermal_.account(std::max(std::abs(sent_torque_nm_), std::abs(measured_torque_nm_)));
  status_.state = state_;
  status_.phase = state_ == SupervisorState::kRunning ? SafeStatePhase::kInactive : safe_.phase();
  status_.velocity_estimate_rad_s = sensors_.last().qd_rad_s;
  status_.thermal_load = thermal_.load();
}

void SafetySupervisor::changeState(SupervisorState to, SupervisorRequest cause) noexcept {
  if (to == state_) return;
  SupervisorEvent e;
  e.kind = SupervisorEventKind::kStateChanged;
  e.from = state_;
  e.to = to;
  e.request = cause;
  e.fault = to == SupervisorState::kFault ? status_.fault : FaultCode::kNone;
  state_ = to;
  status_.state = to;
  postEvent(e);
}

void SafetySupervisor::reject(SupervisorRequest r, RejectReason why, FaultCode fault) noexcept {
  SupervisorEvent e;
  e.kind = SupervisorEventKind::kRequestRejected;
  e.from = e.to = state_;
  e.request = r;
  e.fault = fault;
  e.detail = static_cast<std::uint32_t>(why);
  postEvent(e);
}

void SafetySupervisor::postEvent(SupervisorEvent e) noexcept {
  e.sequence = ++status_.event_count;
  e.cycle = status_.cycle;
  if (status_.events_this_cycle < kMaxEventsPerCycle) {
    status_.events[status_.events_this_cycle++] = e;
  } else {
    ++status_.counters.dropped_events;
  }
}

}  // namespace hybridarm::core
