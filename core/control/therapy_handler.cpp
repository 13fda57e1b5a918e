#include "core/control/therapy_handler.h"

#include <cmath>
#include <stdexcept>

namespace hybridarm::core {
namespace {

const JointProfile& jointAt(const DeviceProfile& profile, std::size_t index) {
  if (index >= profile.joints.size())
    throw std::invalid_argument("therapy handler: no such joint in the profile");
  return profile.joints[index];
}

}  // namespace

TherapyHandler::TherapyHandler(const DeviceProfile& profile, const ControllerConfig& initial,
                               const SafetyLimits& limits, double period_s,
                               const TherapyHandlerOptions& options, const ControllerTuning& tuning)
    : joint_(jointAt(profile, options.joint_index)),
      options_(options),
      controller_(joint_, profile.gravity_m_s2, period_s, initial, tuning),
      supervisor_(joint_, limits, period_s, options.joint_index),
      black_box_(period_s),
      mailbox_(8),
      events_(nextPowerOfTwo(options.event_capacity)) {
  arm_retry_cycles_ = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::llround(options.arm_retry_s / period_s)));
  lease_ns_ = static_cast<std::int64_t>(std::llround(limits.watchdog.operator_lease_s * 1e9));
}

std::optional<std::string> TherapyHandler::checkConfig(const ControllerConfig& config) const {
  if (auto why = checkControllerConfig(config, joint_)) return why;
  // During a session too (#16), not only when it opens: a faster motion applied mid-session is
  // refused here with its reason instead of being stopped by the supervisor's overspeed fault.
  return checkMotionAgainstVelocityLimit(config, supervisor_.limits().velocity.limit_rad_s);
}

std::optional<std::string> TherapyHandler::submitConfig(const ControllerConfig& config) {
  if (auto why = checkConfig(config)) return why;
  if (!mailbox_.push(config))
    return std::string("the controller has not taken the previous settings yet; try again");
  return std::nullopt;
}

void TherapyHandler::onStart(const LoopStartInfo& /*info*/) noexcept {
  run_intent_ = options_.start_on_session_start;
  driving_ = false;
  next_arm_cycle_ = 0;
  settle_wait_cycles_ = 0;
}

void TherapyHandler::onCommand(const LoopCommand& command) noexcept {
  switch (static_cast<TherapyCommand>(command.code)) {
    case TherapyCommand::kStart:
      run_intent_ = true;
      // While Running and yielded to the patient, Start is the therapist's resume (#16).
      if (supervisor_.yielding()) supervisor_.request(SupervisorRequest::kStart);
      break;
    case TherapyCommand::kStop:
      run_intent_ = false;
      supervisor_.request(SupervisorRequest::kStop);
      break;
    case TherapyCommand::kReset:
      supervisor_.request(SupervisorRequest::kReset);
      break;
    case TherapyCommand::kDisarm:
      run_intent_ = false;
      supervisor_.request(SupervisorRequest::kDisarm);
      break;
    case TherapyCommand::kApplyConfig: {
      ControllerConfig config;
      while (mailbox_.pop(config)) controller_.configure(config);
      break;
    }
    case TherapyCommand::kNone:
      break;
  }
}

void TherapyHandler::pursueRunIntent(std::uint64_t cycle) noexcept {
  const SupervisorState state = supervisor_.state();
  if (state == SupervisorState::kFault) {
    run_intent_ = false;  // after a fault the therapist resets and starts again, explicitly
    return;
  }
  if (!run_intent_ || cycle < next_arm_cycle_) return;
  if (state == SupervisorState::kDisabled) {
    // The supervisor arms after arm_plausible_frames plausible frames in a row. Asked at once, it
    // refused every session's first cycles, and the refusal was every record's first event (#17):
    // wait for the sensors, and ask regardless after a retry pause, so that sensors that do not
    // settle are refused and said so.
    if (!supervisor_.sensorsSettled() && ++settle_wait_cycles_ < arm_retry_cycles_) return;
    settle_wait_cycles_ = 0;
    supervisor_.request(SupervisorRequest::kArm);
    next_arm_cycle_ = cycle + arm_retry_cycles_;
  } else if (state == SupervisorState::kReady) {
    supervisor_.request(SupervisorRequest::kStart);
    next_arm_cycle_ = cycle + arm_retry_cycles_;
  }
}

void TherapyHandler::passiveOutputs(const JointSensors& s,
                                    JointControllerOutputs& o) const noexcept {
  const auto& g = joint_.params.geometry;
  o.target_q_rad = s.q_rad;
  o.qp_nm = pneumaticTorque(joint_.params.pneumatics, g.pulley_radius_m,
                            {g.bundle_q_min_rad, g.bundle_q_max_rad}, s.pa_kpa, s.pb_kpa, s.q_rad)
                .torque_nm;
}

void TherapyHandler::checkOperatorLease(std::int64_t loop_time_ns) noexcept {
  const std::uint64_t renewals = lease_renewals_.load(std::memory_order_acquire);
  if (renewals != lease_seen_renewals_) {
    lease_seen_renewals_ = renewals;
    lease_seen_ns_ = loop_time_ns;
  }
  const bool armed = lease_ns_ > 0 && renewals > 0;
  supervisor_.setOperatorLeaseExpired(armed && loop_time_ns - lease_seen_ns_ > lease_ns_);
}

void TherapyHandler::onCycle(const CycleInput& in, CommandFrame& out,
                             ControllerOutputs& outputs) noexcept {
  const std::size_t j = options_.joint_index;
  const JointSensors& sensors = in.sensors->joints[j];
  pursueRunIntent(in.cycle);
  checkOperatorLease(in.loop_time_ns);
  // A late frame still carries fresh sensors: driving on it avoids a one-cycle torque drop; the
  // supervisor counts late exchanges against its watchdog.
  const bool fresh =
      in.read_status == ExchangeStatus::kOk || in.read_status == ExchangeStatus::kLate;
  if (supervisor_.controllerMayDrive() && fresh) {
    drive(sensors, out.joints[j], outputs.joints[j]);
  } else {
    driving_ = supervisor_.controllerMayDrive() && driving_;
    if (driving_) controller_.coast();
    passiveOutputs(sensors, outputs.joints[j]);
  }
  supervisor_.apply(in, out);
  if (!supervisor_.controllerMayDrive()) driving_ = false;
  const SupervisorStatus& status = supervisor_.status();
  outputs.supervisor_state = status.state;
  outputs.fault = status.fault;
  outputs.active_limits = status.active_limits;
  if (driving_) outputs.joints[j].qm_nm = out.joints[j].motor_torque_nm;  // as limited
  publish(in, out, outputs);
}

void TherapyHandler::drive(const JointSensors& sensors, JointCommand& out,
                           JointControllerOutputs& outputs) noexcept {
  if (!driving_) controller_.start(sensors);
  driving_ = true;
  // The reflex's verdict of the last cycle (interaction_monitor.h): yield at once, or track again
  // after the therapist's resume.
  if (supervisor_.yielding() && !controller_.yielding()) controller_.yieldToPatient();
  if (!supervisor_.yielding() && controller_.yielding()) controller_.resume(sensors.q_rad);
  controller_.update(sensors, out, outputs);
  supervisor_.observeInteraction(outputs.qh_estimate_nm, outputs.qd_nm, controller_.tracking());
}

void TherapyHandler::publish(const CycleInput& in, const CommandFrame& out,
                             const ControllerOutputs& outputs) noexcept {
  const SupervisorStatus& status = supervisor_.status();
  for (std::size_t i = 0; i < status.events_this_cycle && i < status.events.size(); ++i) {
    const SupervisorEvent& e = status.events[i];
    if (e.sequence <= last_event_sequence_) continue;
    last_event_sequence_ = e.sequence;
    events_.push(e);  // the black box triggers itself on the fault event (record() below)
  }
  record_.cycle = in.cycle;
  record_.loop_time_ns = in.loop_time_ns;
  record_.plant_time_ns = in.sensors->timestamp_ns;
  record_.emergency_stop = in.emergency_stop;
  record_.read_status = in.read_status;
  record_.sensors = *in.sensors;
  record_.command = out;
  record_.outputs = outputs;
  black_box_.record(record_, status);
}

bool TherapyHandler::readyToEnd() noexcept {
  run_intent_ = false;
  const SupervisorState state = supervisor_.state();
  if (state == SupervisorState::kRunning) {
    supervisor_.request(SupervisorRequest::kStop);  // taken in the next cycle's apply()
    return false;
  }
  if (state == SupervisorState::kStopping) return false;
  const SafeStatePhase phase = supervisor_.status().phase;
  return phase != SafeStatePhase::kBrake && phase != SafeStatePhase::kRamp;
}

void TherapyHandler::onStop() noexcept {
  run_intent_ = false;
  driving_ = false;
}

}  // namespace hybridarm::core
