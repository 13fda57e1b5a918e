#include "device/can/canopen/can_plant.h"

#include <cstdio>

#include "device/can/canopen/can_scaling.h"
#include "device/can/canopen/canopen_codec.h"
#include "device/can/canopen/sdo_client.h"
#include "device/can/transport/can_error.h"

namespace hybridarm::device::can {
namespace {

constexpr int kMaxFramesPerPoll = 32;  // bounds a read's or drain's work against a flooded bus
constexpr std::size_t kDrive = 0;
constexpr std::size_t kPneumatic = 1;

std::string hex(std::uint32_t v, int digits) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%0*X", digits, v);
  return b;
}

}  // namespace

CanPlant::CanPlant(const core::DeviceProfile& profile, double period_s, CanChannel& channel,
                   BusClock& clock, BusPeer* peer)
    : config_(makeCanBusConfig(profile, period_s)),
      channel_(channel),
      clock_(clock),
      peer_(peer),
      period_ns_(static_cast<std::int64_t>(std::llround(period_s * 1e9))) {
  for (std::size_t i = 0; i < config_.drive.tpdos.size(); ++i) {
    expected_mask_ |= 1U << i;
    const PdoLayout& l = config_.drive.tpdos[i];
    for (std::uint8_t k = 0; k < l.count; ++k)
      position_mapped_ = position_mapped_ || l.slots[k].signal == Signal::kPositionActual;
  }
  for (std::size_t i = 0; i < config_.pneumatic.tpdos.size(); ++i) expected_mask_ |= 1U << (4 + i);
  last_frame_.joint_count = 1;
}

CanPlantCounters CanPlant::counters() const noexcept {
  CanPlantCounters c;
  c.syncs = syncs_.get();
  c.reads_ok = ok_.get();
  c.reads_late = late_.get();
  c.reads_missed = missed_.get();
  c.reads_fault = fault_.get();
  c.late_tpdos = late_tpdos_.get();
  c.malformed_frames = malformed_.get();
  c.unexpected_frames = unexpected_.get();
  c.error_frames = error_frames_.get();
  c.send_failures = send_failures_.get();
  c.emcy_frames = emcys_.get();
  c.unsupported_commands = unsupported_.get();
  return c;
}

std::string CanPlant::faultText() const {
  std::string s;
  const auto add = [&s](const std::string& t) { s += (s.empty() ? "" : "; ") + t; };
  const std::uint32_t f = linkFaults();
  if (f & kLinkBusOff)
    add("CAN bus-off: the controller stopped sending after too many errors (wiring, termination, "
        "bit rate)");
  if (f & kLinkIoError) add("the CAN interface reported an error");
  if (f & kLinkDriveHeartbeat)
    add("drive (node " + std::to_string(config_.drive.node_id) + ") silent: heartbeat lost");
  if (f & kLinkPneumaticHeartbeat)
    add("pneumatic node (node " + std::to_string(config_.pneumatic.node_id) +
        ") silent: heartbeat lost");
  if (f & kLinkDriveNotOperational) add("drive left NMT operational");
  if (f & kLinkPneumaticNotOperational) add("pneumatic node left NMT operational");
  if (const auto c = lastDriveEmcy(); c != 0)
    add("drive EMCY " + hex(c, 4) + ": " + std::string(emcyText(c)));
  if (const auto c = lastPneumaticEmcy(); c != 0)
    add("pneumatic node EMCY " + hex(c, 4) + ": " + std::string(emcyText(c)));
  return s;
}

void CanPlant::record(const CanFrame& f) noexcept {
  if (recorder_ == nullptr) return;
  CanFrame r = f;
  r.timestamp_ns = 0;  // a socketpair stamps CLOCK_MONOTONIC; the log wants the epoch
  (void)recorder_->record(r);
}

void CanPlant::dispatch(const CanFrame& f, bool in_window) noexcept {
  if ((f.flags & CanFrame::kError) != 0) {
    error_frames_.bump();
    // Bus-off ends the link; error passive, warnings and protocol errors are counted (the
    // heartbeats and the PDO deadlines judge their effect).
    const auto e = decodeCanError(f);
    if (e && e->fatal()) bus_off_ = true;
    return;
  }
  if ((f.flags & (CanFrame::kRemote | CanFrame::kExtended)) != 0) {
    unexpected_.bump();
    return;
  }
  const std::uint8_t ids[2] = {config_.drive.node_id, config_.pneumatic.node_id};
  for (std::size_t n = 0; n < 2; ++n) {
    if (f.id == kHeartbeatBase + ids[n]) {
      const auto hb = decodeHeartbeat(f);
      if (!hb) {
        malformed_.bump();
        return;
      }
      last_hb_ns_[n] = clock_.nowNs();
      nmt_state_[n] = hb->state;
      return;
    }
    if (f.id == kEmcyBase + ids[n]) {
      const auto e = decodeEmcy(f);
      if (!e) {
        malformed_.bump();
        return;
      }
      emcys_.bump();
      (n == kDrive ? drive_emcy_ : pneu_emcy_).store(e->error_code, std::memory_order_relaxed);
      return;
    }
  }
  const CanNodeConfig* nodes[2] = {&config_.drive, &config_.pneumatic};
  for (std::size_t n = 0; n < 2; ++n) {
    for (std::size_t i = 0; i < nodes[n]->tpdos.size(); ++i) {
      const PdoLayout& l = nodes[n]->tpdos[i];
      if (f.id != l.cob_id) continue;
      if (!decodePdo(l, f, raw_)) {
        malformed_.bump();
        return;
      }
      if (n == kDrive && i == 0) statusword_seen_ = true;
      if (in_window) {
        received_mask_ |= 1U << (4 * n + i);
      } else {
        late_tpdos_.bump();
        late_since_read_ = true;
      }
      return;
    }
  }
  unexpected_.bump();
}

void CanPlant::fillSensors(core::SensorFrame& frame) const noexcept {
  auto raw = [this](Signal sig) { return raw_[static_cast<std::size_t>(sig)]; };
  // Unmapped, the contact reads 0: a profile without it has the GUI's e-stop only (docs).
  frame.emergency_stop_contact = (raw(Signal::kSafetyInputs) & kSafetyInputEmergencyStop) != 0;
  core::JointSensors& s = frame.joints[0];
  s.q_rad = countsToAngle(raw(Signal::kJointAngle));
  s.pa_kpa = rawToPressure(raw(Signal::kPressureA));
  s.pb_kpa = rawToPressure(raw(Signal::kPressureB));
  s.motor_torque_actual_nm = perMilleToTorque(raw(Signal::kTorqueActual), config_.rated_torque_nm);
  s.motor_velocity_rad_s = rawToVelocity(raw(Signal::kVelocityActual));
  s.motor_position_rad = incrementsToMotorAngle(raw(Signal::kPositionActual));
  s.motor_position_valid = position_mapped_;
  const Cia402State st =
      statusword_seen_ ? stateFromStatusword(static_cast<std::uint16_t>(raw(Signal::kStatusword)))
                       : Cia402State::kSwitchOnDisabled;
  s.drive_state = driveStateOf(st);
  s.drive_error_code = 0;
  const std::uint16_t emcy = drive_emcy_.load(std::memory_order_relaxed);
  // An EMCY signals an error (CiA 301 7.2.7) even while the statusword does not (yet) say fault:
  // the drive counts as faulted until its error reset EMCY (code 0x0000).
  if (emcy != 0) s.drive_state = core::DriveState::kFault;
  if (s.drive_state == core::DriveState::kFault) {
    const auto code = static_cast<std::uint32_t>(raw(Signal::kErrorCode));
    // 0x603F when mapped and set, else the last EMCY, else 0xFF00 "device specific" (never 0 in
    // kFault).
    s.drive_error_code = code != 0 ? code : (emcy != 0 ? emcy : 0xFF00U);
  }
}

void CanPlant::receiveAnswers(bool poll_only) noexcept {
  // The bounded wait runs from the later of the SYNC and this call: on the wall clock the read
  // comes a period after the SYNC, and a node thread that was preempted gets the wait again.
  const std::int64_t start = clock_.nowNs();
  const std::int64_t deadline =
      (sync_time_ns_ > start ? sync_time_ns_ : start) + config_.response_wait_ns;
  for (int k = 0; k < kMaxFramesPerPoll; ++k) {
    const bool complete = (received_mask_ & expected_mask_) == expected_mask_;
    std::int64_t wait = 0;
    if (!complete && !poll_only) {
      const std::int64_t left = deadline - clock_.nowNs();
      wait = left > 0 ? left : 0;
    }
    CanFrame f;
    const CanReceiveResult r = channel_.receive(f, std::chrono::nanoseconds(wait));
    if (r == CanReceiveResult::kFrame) {
      record(f);
      dispatch(f, true);
      continue;
    }
    if (r == CanReceiveResult::kError) io_error_ = true;
    break;
  }
}

std::uint32_t CanPlant::linkFaults(std::int64_t now) const noexcept {
  std::uint32_t faults = 0;
  if (bus_off_) faults |= kLinkBusOff;
  if (io_error_) faults |= kLinkIoError;
  if (running_) {
    if (now - last_hb_ns_[kDrive] > config_.drive.heartbeat_timeout_ns)
      faults |= kLinkDriveHeartbeat;
    if (now - last_hb_ns_[kPneumatic] > config_.pneumatic.heartbeat_timeout_ns)
      faults |= kLinkPneumaticHeartbeat;
    if (nmt_state_[kDrive] != NmtState::kOperational) faults |= kLinkDriveNotOperational;
    if (nmt_state_[kPneumatic] != NmtState::kOperational) faults |= kLinkPneumaticNotOperational;
  }
  if (pneu_emcy_.load(std::memory_order_relaxed) != 0) faults |= kLinkPneumaticEmcy;
  return faults;
}

core::ExchangeStatus CanPlant::read(core::SensorFrame& out) noexcept {
  receiveAnswers(peer_ != nullptr || clock_.simulated());
  const std::int64_t now = clock_.nowNs();
  const std::uint32_t faults = linkFaults(now);
  link_faults_.store(faults, std::memory_order_relaxed);

  const bool complete = (received_mask_ & expected_mask_) == expected_mask_;
  core::ExchangeStatus status = core::ExchangeStatus::kOk;
  if (faults != 0) {
    status = core::ExchangeStatus::kFault;
    fault_.bump();
  } else if (complete) {
    ok_.bump();
  } else if (late_since_read_) {
    status = core::ExchangeStatus::kLate;
    late_.bump();
  } else {
    status = core::ExchangeStatus::kMissed;
    missed_.bump();
  }
  late_since_read_ = false;
  // A missed exchange keeps the previous frame (plant.h); otherwise the newest values, fresh or
  // late.
  if (status != core::ExchangeStatus::kMissed) {
    last_frame_.sequence = ++sequence_;
    last_frame_.timestamp_ns = now;
    fillSensors(last_frame_);
  }
  out.timestamp_ns = last_frame_.timestamp_ns;
  out.sequence = last_frame_.sequence;
  out.joint_count = 1;
  out.joints[0] = last_frame_.joints[0];
  out.emergency_stop_contact = last_frame_.emergency_stop_contact;
  out.truth_valid = false;
  return status;
}

core::ExchangeStatus CanPlant::write(const core::CommandFrame& in) noexcept {
  if (peer_ != nullptr) peer_->service();
  for (int k = 0; k < kMaxFramesPerPoll; ++k) {  // what arrived after the last read's wait
    CanFrame f;
    const CanReceiveResult r = channel_.receive(f, std::chrono::nanoseconds(0));
    if (r != CanReceiveResult::kFrame) {
      if (r == CanReceiveResult::kError) io_error_ = true;
      break;
    }
    record(f);
    dispatch(f, false);
  }
  const core::JointCommand cmd = in.joint_count > 0 ? in.joints[0] : core::JointCommand{};
  const Cia402State st = statusword_seen_
                             ? stateFromStatusword(static_cast<std::uint16_t>(
                                   raw_[static_cast<std::size_t>(Signal::kStatusword)]))
                             : Cia402State::kSwitchOnDisabled;
  raw_[static_cast<std::size_t>(Signal::kControlword)] = master_.controlword(cmd.enable, st);
  const double torque = Cia402Master::torqueAllowed(cmd.enable, st) ? cmd.motor_torque_nm : 0.0;
  raw_[static_cast<std::size_t>(Signal::kTargetTorque)] =
      torqueToPerMille(torque, config_.rated_torque_nm);
  const auto valves = [this](const core::BundleCommand& b, Signal inlet, Signal exhaust) {
    double in_open = 0.0;
    double ex_open = 0.0;
    if (b.mode == core::BundleCommandMode::kValves) {
      in_open = b.inlet_opening;
      ex_open = b.exhaust_opening;
    } else {
      unsupported_.bump();  // the node has no regulator: hold the air (both valves closed)
    }
    raw_[static_cast<std::size_t>(inlet)] = openingToRaw(in_open);
    raw_[static_cast<std::size_t>(exhaust)] = openingToRaw(ex_open);
  };
  valves(cmd.bundle_a, Signal::kInletA, Signal::kExhaustA);
  valves(cmd.bundle_b, Signal::kInletB, Signal::kExhaustB);

  core::ExchangeStatus status = core::ExchangeStatus::kOk;
  const auto send_one = [this, &status](const CanFrame& f) {
    const CanSendResult r = channel_.send(f);
    if (r == CanSendResult::kOk) {
      record(f);
      return;
    }
    send_failures_.bump();
    if (r == CanSendResult::kError) {
      status = core::ExchangeStatus::kFault;
    } else if (status == core::ExchangeStatus::kOk) {
      status = core::ExchangeStatus::kMissed;  // ENOBUFS: not sent this cycle, counted
    }
  };
  for (const auto& l : config_.drive.rpdos) send_one(encodePdo(l, raw_));
  for (const auto& l : config_.pneumatic.rpdos) send_one(encodePdo(l, raw_));
  send_one(encodeSync(config_.sync_cob_id, 0));
  syncs_.bump();
  received_mask_ = 0;
  sync_time_ns_ = clock_.nowNs();
  if (peer_ != nullptr) peer_->service();
  clock_.advance(period_ns_);
  return status;
}

}  // namespace hybridarm::device::can
