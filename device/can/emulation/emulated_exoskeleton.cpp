#include "device/can/emulation/emulated_exoskeleton.h"

#include <linux/can/error.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "device/can/canopen/can_scaling.h"

namespace hybridarm::device::can {
namespace {

constexpr std::uint32_t kSiUnitVelocityRpm = 0x00B44700;

std::size_t idx(Signal s) noexcept { return static_cast<std::size_t>(s); }

/// CiA 301 0x1001 bits for an error code's class.
std::uint8_t errorRegisterFor(std::uint16_t code) noexcept {
  std::uint8_t r = 0x01;
  switch (code >> 12) {
    case 0x2:
      r |= 0x02;
      break;
    case 0x3:
      r |= 0x04;
      break;
    case 0x4:
      r |= 0x08;
      break;
    case 0x8:
      r |= 0x10;
      break;
    default:
      r |= 0x80;
      break;
  }
  return r;
}

}  // namespace

EmulatedExoskeleton::EmulatedExoskeleton(const CanBusConfig& config, SimulatedPlant& plant,
                                         CanChannel& channel, BusClock& clock)
    : sync_cob_id_(config.sync_cob_id),
      plant_(plant),
      channel_(channel),
      clock_(clock),
      rated_torque_nm_(config.rated_torque_nm),
      drive_node_(config.drive.node_id, NodeRole::kDrive, "EPOS4 (emulated)", channel, clock),
      pneu_node_(config.pneumatic.node_id, NodeRole::kPneumatic,
                 "HybridArm pneumatic node (emulated)", channel, clock),
      period_ns_(static_cast<std::int64_t>(std::llround(config.period_s * 1e9))) {
  // EPOS4 objects the master configures or reads (CiA 402-2, EPOS4 Firmware Specification).
  drive_node_.define(0x6060, 0x00, {1, true, 0, {}, {0, 10}});
  drive_node_.define(0x6061, 0x00, {1, false, 0, {}, {}});
  drive_node_.define(
      0x6076, 0x00,
      {4, false, static_cast<std::uint32_t>(std::lround(rated_torque_nm_ * 1e6)), {}, {}});
  drive_node_.define(
      0x60A9, 0x00,
      {4, true, kSiUnitVelocityRpm, {}, {kSiUnitVelocityRpm, kSiUnitVelocityMilliRpm}});
  // 0x6072 max torque, 0x6073 max current: thousandths of 0x6076 / 0x6075; the EPOS4's
  // defaults before the master writes the profile's limits.
  drive_node_.define(0x6072, 0x00, {2, true, 1000, {}, {}});
  drive_node_.define(0x6073, 0x00, {2, true, 1000, {}, {}});
  for (const auto& [index, size] : {std::pair<std::uint16_t, std::uint8_t>{0x6040, 2},
                                    {0x6041, 2},
                                    {0x6071, 2},
                                    {0x6077, 2},
                                    {0x606C, 4},
                                    {0x6064, 4},
                                    {0x603F, 2}}) {
    drive_node_.define(index, 0x00, {size, index == 0x6040 || index == 0x6071, 0, {}, {}});
  }
  for (std::uint8_t s = 1; s <= 4; ++s) pneu_node_.define(0x2000, s, {2, true, 0, {}, {}});
  for (std::uint8_t s = 1; s <= 3; ++s)
    pneu_node_.define(0x2100, s, {static_cast<std::uint8_t>(s == 3 ? 4 : 2), false, 0, {}, {}});
  pneu_node_.define(0x2100, 0x04, {1, false, 0, {}, {}});
  // The node's deadline, hold time and vent opening (#16): 0 (off) until the master writes them.
  for (std::uint8_t s = 1; s <= 3; ++s) pneu_node_.define(0x2200, s, {2, true, 0, {}, {}});
  (void)plant_.read(frame_);
}

void EmulatedExoskeleton::emit(EmulatedNode& node, const CanFrame& f, bool hold) noexcept {
  if (hold && held_count_ < held_.size()) {
    held_[held_count_++] = Held{&node, f};
    return;
  }
  (void)node.send(f);
}

void EmulatedExoskeleton::enterFault(std::uint16_t code) noexcept {
  if (cia402_.state() == Cia402State::kFault) return;
  cia402_.fault();
  error_code_ = code;
  drive_fault_ns_ = clock_.nowNs();
  sendEmcy(drive_node_, code);
}

void EmulatedExoskeleton::sendEmcy(EmulatedNode& node, std::uint16_t code) noexcept {
  Emcy e;
  e.node_id = node.nodeId();
  e.error_code = code;
  e.error_register = errorRegisterFor(code);
  (void)node.send(encodeEmcy(e));
}

void EmulatedExoskeleton::injectEvents() noexcept {
  if (faults_.bus_off.exchange(false)) {
    CanFrame f;
    f.id = CAN_ERR_BUSOFF;
    f.flags = CanFrame::kError;
    f.dlc = 8;
    (void)channel_.send(f);
  }
  if (const std::uint16_t c = faults_.drive_fault_code.exchange(0); c != 0) enterFault(c);
  if (const std::uint16_t c = faults_.drive_emcy_code.exchange(0); c != 0) sendEmcy(drive_node_, c);
  if (const std::uint16_t c = faults_.pneumatic_emcy_code.exchange(0); c != 0)
    sendEmcy(pneu_node_, c);
}

void EmulatedExoskeleton::onSync() noexcept {
  ++counters_.syncs;
  const bool drive_op = drive_node_.operational();
  const bool pneu_op = pneu_node_.operational();
  if (drive_op) applyControlword();
  stepPlant(drive_op, pneu_op);
  last_step_ns_ = clock_.nowNs();
  fillTpdoSignals();
  sendTpdos(drive_op, pneu_op);
  if (faults_.unexpected_syncs.load(std::memory_order_relaxed) > 0) {
    faults_.unexpected_syncs.fetch_sub(1, std::memory_order_relaxed);
    sendStrayFrames();
  }
}

void EmulatedExoskeleton::applyControlword() noexcept {
  const bool was_fault = cia402_.state() == Cia402State::kFault;
  cia402_.applyControlword(static_cast<std::uint16_t>(raw_[idx(Signal::kControlword)]));
  if (was_fault && cia402_.state() != Cia402State::kFault) {
    error_code_ = 0;
    Emcy e;  // error reset (CiA 301 7.2.7.1): code 0x0000
    e.node_id = drive_node_.nodeId();
    (void)drive_node_.send(encodeEmcy(e));
  }
}

void EmulatedExoskeleton::stepPlant(bool drive_op, bool pneu_op) noexcept {
  (void)plant_.write(commandFromRpdos(drive_op, pneu_op));
  (void)plant_.read(frame_);
}

double EmulatedExoskeleton::deliveredTorqueNm() const noexcept {
  // The drive's own limit 0x6072 (#16): it never delivers more, whatever the master asks.
  const double target = perMilleToTorque(raw_[idx(Signal::kTargetTorque)], rated_torque_nm_);
  const double max_nm = drive_node_.value(0x6072, 0x00) * 1e-3 * rated_torque_nm_;
  return std::clamp(target, -max_nm, max_nm);
}

core::CommandFrame EmulatedExoskeleton::commandFromRpdos(bool drive_op,
                                                         bool pneu_op) const noexcept {
  core::CommandFrame cmd;
  cmd.joint_count = 1;
  core::JointCommand& j = cmd.joints[0];
  j.enable = drive_op && cia402_.state() == Cia402State::kOperationEnabled;
  j.motor_torque_nm = j.enable ? deliveredTorqueNm() : 0.0;
  PneumaticDeadline::Openings v{};
  if (pneu_op) {
    v = pneu_deadline_.apply({raw_[idx(Signal::kInletA)], raw_[idx(Signal::kExhaustA)],
                              raw_[idx(Signal::kInletB)], raw_[idx(Signal::kExhaustB)]},
                             pneu_node_.value(0x2200, 0x03));
  }
  if (const int s = faults_.stuck_valve.load(std::memory_order_relaxed); s >= 0 && s < 4) {
    v[static_cast<std::size_t>(s)] = faults_.stuck_opening.load(std::memory_order_relaxed);
  }
  v[1] += faults_.leak_a.load(std::memory_order_relaxed);
  v[3] += faults_.leak_b.load(std::memory_order_relaxed);
  j.bundle_a = {core::BundleCommandMode::kValves, rawToOpening(v[0]), rawToOpening(v[1]), 0.0};
  j.bundle_b = {core::BundleCommandMode::kValves, rawToOpening(v[2]), rawToOpening(v[3]), 0.0};
  return cmd;
}

void EmulatedExoskeleton::fillTpdoSignals() noexcept {
  const core::JointSensors& s = frame_.joints[0];
  raw_[idx(Signal::kStatusword)] = cia402_.statusword();
  raw_[idx(Signal::kTorqueActual)] = torqueToPerMille(s.motor_torque_actual_nm, rated_torque_nm_);
  raw_[idx(Signal::kVelocityActual)] =
      drive_node_.value(0x60A9, 0x00) == kSiUnitVelocityMilliRpm
          ? velocityToRaw(s.motor_velocity_rad_s)
          : saturatedRound(s.motor_velocity_rad_s * 60.0 / (2.0 * std::numbers::pi), -2147483648.0,
                           2147483647.0);
  raw_[idx(Signal::kPositionActual)] = motorAngleToIncrements(s.motor_position_rad);
  raw_[idx(Signal::kErrorCode)] = error_code_;
  raw_[idx(Signal::kPressureA)] = pressureToRaw(s.pa_kpa);
  raw_[idx(Signal::kPressureB)] = pressureToRaw(s.pb_kpa);
  raw_[idx(Signal::kSafetyInputs)] =
      faults_.estop_contact.load(std::memory_order_relaxed) ? kSafetyInputEmergencyStop : 0;
  if (!faults_.freeze_joint_angle.load(std::memory_order_relaxed))
    raw_[idx(Signal::kJointAngle)] = angleToCounts(s.q_rad);
}

void EmulatedExoskeleton::sendTpdos(bool drive_op, bool pneu_op) noexcept {
  const bool hold = faults_.late_syncs.load(std::memory_order_relaxed) > 0;
  if (hold) faults_.late_syncs.fetch_sub(1, std::memory_order_relaxed);
  const bool malformed = faults_.malformed_syncs.load(std::memory_order_relaxed) > 0;
  if (malformed) faults_.malformed_syncs.fetch_sub(1, std::memory_order_relaxed);
  if (drive_op) {
    for (std::size_t i = 0; i < drive_node_.tpdos().size(); ++i) {
      CanFrame f = encodePdo(drive_node_.tpdos()[i], raw_);
      if (malformed && i == 0) f.dlc = 3;
      emit(drive_node_, f, hold);
    }
  }
  if (pneu_op) {
    for (const auto& l : pneu_node_.tpdos()) emit(pneu_node_, encodePdo(l, raw_), hold);
  }
}

void EmulatedExoskeleton::sendStrayFrames() noexcept {
  CanFrame stray;  // an identifier nobody on this bus uses
  stray.id = 0x123;
  stray.dlc = 8;
  (void)channel_.send(stray);
  CanFrame rtr;  // a remote request for the drive's TPDO1
  rtr.id = drive_node_.tpdos().empty() ? 0x181 : drive_node_.tpdos()[0].cob_id;
  rtr.flags = CanFrame::kRemote;
  (void)channel_.send(rtr);
  CanFrame ext;  // an extended frame
  ext.id = 0x18FF0001;
  ext.flags = CanFrame::kExtended;
  ext.dlc = 2;
  (void)channel_.send(ext);
}

void EmulatedExoskeleton::handle(const CanFrame& f) noexcept {
  ++counters_.frames_in;
  if ((f.flags & (CanFrame::kError | CanFrame::kRemote | CanFrame::kExtended)) != 0) return;
  if (f.id == kNmtCobId) {
    if (const auto r = decodeNmt(f)) {
      const bool reset =
          r->command == NmtCommand::kResetNode || r->command == NmtCommand::kResetCommunication;
      if (drive_node_.handleNmt(*r) && reset) {
        cia402_.powerOn();
        error_code_ = 0;
        raw_[idx(Signal::kControlword)] = 0;
        raw_[idx(Signal::kTargetTorque)] = 0;
      }
      const bool for_pneumatic = pneu_node_.handleNmt(*r);
      if (for_pneumatic) pneu_deadline_.restart();  // from the next RPDO on
      if (for_pneumatic && reset) {
        for (const Signal s :
             {Signal::kInletA, Signal::kExhaustA, Signal::kInletB, Signal::kExhaustB})
          raw_[idx(s)] = 0;
      }
    }
    return;
  }
  if (isSync(f, sync_cob_id_)) {
    onSync();
    return;
  }
  if (f.id == kSdoRxBase + drive_node_.nodeId()) {
    drive_node_.handleSdo(f);
    drive_node_.define(0x6061, 0x00,
                       {1, false, drive_node_.value(0x6060, 0x00), {}, {}});  // display = mode
    return;
  }
  if (f.id == kSdoRxBase + pneu_node_.nodeId()) {
    pneu_node_.handleSdo(f);
    return;
  }
  for (EmulatedNode* node : {&drive_node_, &pneu_node_}) {
    if (!node->operational()) continue;  // CiA 301: PDOs only in NMT operational
    for (std::size_t i = 0; i < node->rpdos().size(); ++i) {
      const PdoLayout& l = node->rpdos()[i];
      if (f.id != l.cob_id) continue;
      if (decodePdo(l, f, raw_)) {
        ++counters_.rpdos;
        if (node == &drive_node_ && i == 0) last_rpdo1_ns_ = clock_.nowNs();
        if (node == &pneu_node_) pneu_deadline_.onRpdo(clock_.nowNs());
      } else {
        ++counters_.bad_rpdos;
      }
      return;
    }
  }
}

void EmulatedExoskeleton::service() noexcept {
  drive_node_.silent.store(faults_.drive_silent.load(std::memory_order_relaxed),
                           std::memory_order_relaxed);
  pneu_node_.silent.store(faults_.pneumatic_silent.load(std::memory_order_relaxed),
                          std::memory_order_relaxed);
  for (std::size_t i = 0; i < held_count_; ++i) (void)held_[i].node->send(held_[i].frame);
  held_count_ = 0;
  injectEvents();
  for (int k = 0; k < 64; ++k) {
    CanFrame f;
    if (channel_.receive(f, std::chrono::nanoseconds(0)) != CanReceiveResult::kFrame) break;
    if (!faults_.bus_down.load(std::memory_order_relaxed)) handle(f);
  }
  const std::int64_t now = clock_.nowNs();
  checkDeadlines(now);
  stepWithoutSync(now);
  drive_node_.tick();
  pneu_node_.tick();
}

DeadlineEvents EmulatedExoskeleton::deadlineEvents() const noexcept {
  DeadlineEvents e;
  e.drive_last_rpdo_ns = last_rpdo1_ns_;
  e.pneumatic_last_rpdo_ns = pneu_deadline_.lastRpdoNs();
  e.drive_fault_ns = drive_fault_ns_;
  e.valves_closed_ns = pneu_deadline_.closedNs();
  e.vent_ns = pneu_deadline_.ventNs();
  return e;
}

void EmulatedExoskeleton::checkDeadlines(std::int64_t now) noexcept {
  // The drive's second watchdog: no RPDO1 within 0x1400:05 while operation is enabled -> 0x8250.
  const std::uint16_t timeout_ms = drive_node_.rpdo1TimeoutMs();
  if (timeout_ms > 0 && drive_node_.operational() &&
      cia402_.state() == Cia402State::kOperationEnabled &&
      now - last_rpdo1_ns_ > static_cast<std::int64_t>(timeout_ms) * 1'000'000) {
    enterFault(0x8250);
  }
  if (pneu_node_.operational())
    pneu_deadline_.check(now, pneu_node_.value(0x2200, 0x01), pneu_node_.value(0x2200, 0x02));
}

void EmulatedExoskeleton::stepWithoutSync(std::int64_t now) noexcept {
  // The arm does not wait for the master: once SYNCs have begun and then stop for more than a
  // period and a half, the plant goes on in steps of one period under what the nodes apply now
  // (their watchdogs' safe outputs). Without TPDOs: those answer SYNCs only (type 1). Only on the
  // simulation clock: on the wall clock a late SYNC (a stalled VM) would step the plant twice and
  // put it ahead of the loop that counts one period per exchange.
  if (last_step_ns_ == 0 || !clock_.simulated()) return;
  for (int k = 0; k < 64 && now - last_step_ns_ > period_ns_ + period_ns_ / 2; ++k) {
    stepPlant(drive_node_.operational(), pneu_node_.operational());
    last_step_ns_ += period_ns_;
    ++steps_without_sync_;
  }
}

void EmulatedExoskeleton::serviceWaiting(std::chrono::nanoseconds timeout) noexcept {
  CanFrame f;
  if (channel_.receive(f, timeout) == CanReceiveResult::kFrame &&
      !faults_.bus_down.load(std::memory_order_relaxed)) {
    handle(f);
  }
  service();
}

}  // namespace hybridarm::device::can
