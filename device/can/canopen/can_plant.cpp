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
  for (std::size_t i = 0; i < config_.drive.tpdos.size(); ++i) expected_mask_ |= 1U << i;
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

void CanPlant::fillSensors(core::JointSensors& s) const noexcept {
  auto raw = [this](Signal sig) { return raw_[static_cast<std::size_t>(sig)]; };
  s.q_rad = countsToAngle(raw(Signal::kJointAngle));
  s.pa_kpa = rawToPressure(raw(Signal::kPressureA));
  s.pb_kpa = rawToPressure(raw(Signal::kPressureB));
  s.motor_torque_actual_nm = perMilleToTorque(raw(Signal::kTorqueActual), config_.rated_torque_nm);
  s.motor_velocity_rad_s = rawToVelocity(raw(Signal::kVelocityActual));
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

core::ExchangeStatus CanPlant::read(core::SensorFrame& out) noexcept {
  const bool poll_only = peer_ != nullptr || clock_.simulated();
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
  const std::int64_t now = clock_.nowNs();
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
    fillSensors(last_frame_.joints[0]);
  }
  out.timestamp_ns = last_frame_.timestamp_ns;
  out.sequence = last_frame_.sequence;
  out.joint_count = 1;
  out.joints[0] = last_frame_.joints[0];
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
  const auto sendOne = [this, &status](const CanFrame& f) {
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
  for (const auto& l : config_.drive.rpdos) sendOne(encodePdo(l, raw_));
  for (const auto& l : config_.pneumatic.rpdos) sendOne(encodePdo(l, raw_));
  sendOne(encodeSync(config_.sync_cob_id, 0));
  syncs_.bump();
  received_mask_ = 0;
  sync_time_ns_ = clock_.nowNs();
  if (peer_ != nullptr) peer_->service();
  clock_.advance(period_ns_);
  return status;
}

void CanPlant::configureNode(BusLink& link, const CanNodeConfig& node, bool is_drive,
                             std::vector<std::string>& report) {
  SdoClient sdo(link, node.node_id, node.sdo_timeout_ns);
  const std::string who = node.name + " (node " + std::to_string(node.node_id) + ")";
  const auto check = [&who](const SdoResult& r, const std::string& what) {
    if (!r.ok()) throw CanStartupError(who + ": " + what + " failed: " + r.message());
  };
  std::vector<std::uint8_t> name;
  check(sdo.upload(0x1008, 0x00, name), "reading the device name 0x1008");
  report.push_back(who + ": device name \"" + std::string(name.begin(), name.end()) + "\"");
  check(sdo.writeU16(0x1017, 0x00, node.heartbeat_period_ms),
        "setting the heartbeat producer time 0x1017");
  const auto mapPdos = [&](const std::vector<PdoLayout>& pdos, std::uint16_t comm,
                           std::uint16_t map, const char* kind) {
    for (std::size_t i = 0; i < pdos.size(); ++i) {
      const auto& l = pdos[i];
      const auto c = static_cast<std::uint16_t>(comm + i);
      const auto m = static_cast<std::uint16_t>(map + i);
      const std::string what =
          std::string(kind) + std::to_string(i + 1) + " (" + hex(l.cob_id, 3) + ")";
      // CiA 301 7.4.8: disable the PDO (COB-ID bit 31), clear the mapping, map, count, enable.
      check(sdo.writeU32(c, 0x01, 0x80000000U | l.cob_id), "disabling " + what);
      check(sdo.writeU8(m, 0x00, 0), "clearing the mapping of " + what);
      for (std::uint8_t k = 0; k < l.count; ++k) {
        const ObjectInfo& o = objectOf(l.slots[k].signal);
        const std::uint32_t entry = (static_cast<std::uint32_t>(o.index) << 16) |
                                    (static_cast<std::uint32_t>(o.subindex) << 8) | o.bits;
        check(sdo.writeU32(m, static_cast<std::uint8_t>(k + 1), entry),
              "mapping " + hex(o.index, 4) + " (" + std::string(o.name) + ") into " + what);
      }
      check(sdo.writeU8(m, 0x00, l.count), "setting the object count of " + what);
      check(sdo.writeU8(c, 0x02, 1), "setting " + what + " synchronous (transmission type 1)");
      check(sdo.writeU32(c, 0x01, l.cob_id), "enabling " + what);
    }
  };
  mapPdos(node.rpdos, 0x1400, 0x1600, "RPDO");
  mapPdos(node.tpdos, 0x1800, 0x1A00, "TPDO");
  if (is_drive) {
    check(sdo.writeU8(0x6060, 0x00, static_cast<std::uint8_t>(kModeCyclicSynchronousTorque)),
          "setting modes of operation 0x6060 to 10 (cyclic synchronous torque)");
    check(sdo.writeU32(0x60A9, 0x00, kSiUnitVelocityMilliRpm),
          "setting the velocity unit 0x60A9 to 0.001 rpm");
    // The second watchdog: RPDO1's deadline (CiA 301 0x1400:05, event timer as deadline
    // monitoring); the EPOS4 faults with 0x8250 "RPDO timeout" when no RPDO1 arrives in time.
    check(sdo.writeU16(0x1400, 0x05, config_.drive_rpdo_timeout_ms),
          "setting the RPDO1 timeout 0x1400:05");
    std::uint32_t rated_unm = 0;
    check(sdo.readU32(0x6076, 0x00, rated_unm), "reading the motor rated torque 0x6076");
    const double rated_nm = rated_unm * 1e-6;  // EPOS4: 0x6076 in uN m
    if (std::abs(rated_nm - config_.rated_torque_nm) > 0.01 * config_.rated_torque_nm) {
      char b[200];
      std::snprintf(b, sizeof b,
                    "%s: motor rated torque 0x6076 is %.4f N m, the profile's "
                    "motor_nominal_torque_nm is %.4f N m; "
                    "target torques would be scaled wrongly",
                    who.c_str(), rated_nm, config_.rated_torque_nm);
      throw CanStartupError(b);
    }
    std::uint32_t mode = 0;
    check(sdo.readU32(0x6061, 0x00, mode), "reading modes of operation display 0x6061");
    if (static_cast<std::int8_t>(mode & 0xFF) != kModeCyclicSynchronousTorque) {
      throw CanStartupError(
          who + ": modes of operation display 0x6061 is " +
          std::to_string(static_cast<int>(static_cast<std::int8_t>(mode & 0xFF))) +
          ", expected 10 (CST)");
    }
    report.push_back(who + ": CST mode, rated torque " + std::to_string(rated_nm) +
                     " N m, RPDO timeout " + std::to_string(config_.drive_rpdo_timeout_ms) + " ms");
  }
  report.push_back(who + ": " + std::to_string(node.rpdos.size()) + " RPDO(s), " +
                   std::to_string(node.tpdos.size()) + " TPDO(s) mapped, heartbeat " +
                   std::to_string(node.heartbeat_period_ms) + " ms");
}

std::vector<std::string> CanPlant::start() {
  std::vector<std::string> report;
  report.push_back(describeBusLoad(config_.bus_frames, config_.bitrate_bit_s));
  running_ = false;
  BusLink link(channel_, clock_, peer_);
  link.setObserver([this](const CanFrame& f) { dispatch(f, false); });
  link.setTap([this](const CanFrame& f) { record(f); });
  const CanNodeConfig* nodes[2] = {&config_.drive, &config_.pneumatic};
  for (const CanNodeConfig* n : nodes) {
    const std::string who = n->name + " (node " + std::to_string(n->node_id) + ")";
    if (!link.send(encodeNmt(NmtCommand::kResetNode, n->node_id))) {
      throw CanStartupError("cannot send NMT reset node to the " + who + " on " +
                            config_.interface_name);
    }
    const std::uint32_t hb = kHeartbeatBase + n->node_id;
    CanFrame f;
    const bool booted = link.waitFor(
        n->boot_timeout_ns,
        [hb](const CanFrame& c) {
          return c.id == hb && c.dlc == 1 && c.data[0] == 0 && c.flags == 0;
        },
        f);
    if (!booted) {
      throw CanStartupError(who + " absent: no boot-up message within " +
                            std::to_string(n->boot_timeout_ns / 1'000'000) +
                            " ms after NMT reset node (check power, wiring, node ID and bit rate)");
    }
    report.push_back(who + ": boot-up after reset node");
  }
  configureNode(link, config_.drive, true, report);
  configureNode(link, config_.pneumatic, false, report);
  for (const CanNodeConfig* n : nodes) {
    (void)link.send(encodeNmt(NmtCommand::kStart, n->node_id));
    const std::uint32_t hb = kHeartbeatBase + n->node_id;
    CanFrame f;
    const bool up = link.waitFor(
        n->heartbeat_timeout_ns,
        [hb](const CanFrame& c) {
          return c.id == hb && c.dlc == 1 && c.data[0] == 0x05 && c.flags == 0;
        },
        f);
    const std::string who = n->name + " (node " + std::to_string(n->node_id) + ")";
    if (!up) {
      throw CanStartupError(who + ": no heartbeat in NMT operational within " +
                            std::to_string(n->heartbeat_timeout_ns / 1'000'000) +
                            " ms after NMT start");
    }
    dispatch(f, false);
    report.push_back(who + ": operational");
  }
  // First exchange, drive disabled and valves closed, so that the first read() has data.
  running_ = true;
  const core::CommandFrame safe{};
  for (int attempt = 0; attempt < 100; ++attempt) {
    (void)write(safe);
    core::SensorFrame frame;
    const core::ExchangeStatus s = read(frame);
    if (s == core::ExchangeStatus::kOk) {
      report.push_back("first SYNC answered: drive " +
                       std::string(cia402StateName(stateFromStatusword(static_cast<std::uint16_t>(
                           raw_[static_cast<std::size_t>(Signal::kStatusword)])))) +
                       ", q = " + std::to_string(frame.joints[0].q_rad) + " rad");
      return report;
    }
    if (s == core::ExchangeStatus::kFault)
      throw CanStartupError("first exchange failed: " + faultText());
  }
  throw CanStartupError("no complete set of TPDOs after 100 SYNCs: the nodes do not answer SYNC");
}

}  // namespace hybridarm::device::can
