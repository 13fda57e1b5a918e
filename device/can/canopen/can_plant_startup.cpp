// CanPlant's start-up (docs/can-protocol.md "Start-up"): reset the nodes and wait for their
// boot-up, configure each by SDO (device name, heartbeat, PDO mappings; the drive's mode, units,
// RPDO deadline and rated torque), start them and make the first exchange. A second translation
// unit of CanPlant: the cycle's code stays apart from what runs once.
#include <cstdio>

#include "device/can/canopen/can_plant.h"
#include "device/can/canopen/can_scaling.h"
#include "device/can/canopen/canopen_codec.h"
#include "device/can/canopen/sdo_client.h"

namespace hybridarm::device::can {
namespace {

std::string hex(std::uint32_t v, int digits) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%0*X", digits, v);
  return b;
}

std::string whoIs(const CanNodeConfig& node) {
  return node.name + " (node " + std::to_string(node.node_id) + ")";
}

/// Throws CanStartupError naming the node and the step when an SDO transfer failed.
void checkSdo(const std::string& who, const SdoResult& r, const std::string& what) {
  if (!r.ok()) throw CanStartupError(who + ": " + what + " failed: " + r.message());
}

/// Maps `pdos` into the node's communication (`comm` + i) and mapping (`map` + i) objects.
void mapPdos(SdoClient& sdo, const std::string& who, const std::vector<PdoLayout>& pdos,
             std::uint16_t comm, std::uint16_t map, const char* kind) {
  for (std::size_t i = 0; i < pdos.size(); ++i) {
    const auto& l = pdos[i];
    const auto c = static_cast<std::uint16_t>(comm + i);
    const auto m = static_cast<std::uint16_t>(map + i);
    const std::string what =
        std::string(kind) + std::to_string(i + 1) + " (" + hex(l.cob_id, 3) + ")";
    // CiA 301 7.4.8: disable the PDO (COB-ID bit 31), clear the mapping, map, count, enable.
    checkSdo(who, sdo.writeU32(c, 0x01, 0x80000000U | l.cob_id), "disabling " + what);
    checkSdo(who, sdo.writeU8(m, 0x00, 0), "clearing the mapping of " + what);
    for (std::uint8_t k = 0; k < l.count; ++k) {
      const ObjectInfo& o = objectOf(l.slots[k].signal);
      const std::uint32_t entry = (static_cast<std::uint32_t>(o.index) << 16) |
                                  (static_cast<std::uint32_t>(o.subindex) << 8) | o.bits;
      checkSdo(who, sdo.writeU32(m, static_cast<std::uint8_t>(k + 1), entry),
               "mapping " + hex(o.index, 4) + " (" + std::string(o.name) + ") into " + what);
    }
    checkSdo(who, sdo.writeU8(m, 0x00, l.count), "setting the object count of " + what);
    checkSdo(who, sdo.writeU8(c, 0x02, 1),
             "setting " + what + " synchronous (transmission type 1)");
    checkSdo(who, sdo.writeU32(c, 0x01, l.cob_id), "enabling " + what);
  }
}

/// Writes a u16 object, reads it back and refuses a node that keeps another value: a safety
/// setting the node ignored must stop the start-up, not the patient's session later (#16).
void writeAndVerifyU16(SdoClient& sdo, const std::string& who, std::uint16_t index,
                       std::uint8_t sub, std::uint16_t value, const std::string& what,
                       const char* unit) {
  const std::string object = what + " " + hex(index, 4) + ":" + hex(sub, 2).substr(2);
  checkSdo(who, sdo.writeU16(index, sub, value),
           "setting " + object + " to " + std::to_string(value) + unit);
  std::uint32_t back = 0;
  checkSdo(who, sdo.readU32(index, sub, back), "reading back " + object);
  if ((back & 0xFFFFU) != value) {
    throw CanStartupError(who + ": " + object + " reads back " + std::to_string(back & 0xFFFFU) +
                          unit + " after " + std::to_string(value) + unit +
                          " was written; the node does not keep this limit, refusing to start "
                          "(docs/can-protocol.md)");
  }
}

}  // namespace

void CanPlant::configureDriveLimits(SdoClient& sdo, const std::string& who,
                                    std::vector<std::string>& report) {
  // CiA 402 0x6072 / 0x6073: thousandths of the rated torque 0x6076 and rated current 0x6075.
  writeAndVerifyU16(sdo, who, 0x6072, 0x00, config_.drive_max_torque_per_mille, "max torque",
                    " per mille");
  writeAndVerifyU16(sdo, who, 0x6073, 0x00, config_.drive_max_current_per_mille, "max current",
                    " per mille");
  char b[160];
  std::snprintf(b, sizeof b,
                "%s: max torque 0x6072 %u per mille (%.3f N m), max current 0x6073 %u "
                "per mille, read back",
                who.c_str(), config_.drive_max_torque_per_mille,
                config_.drive_max_torque_per_mille * 1e-3 * config_.rated_torque_nm,
                config_.drive_max_current_per_mille);
  report.push_back(b);
}

void CanPlant::configurePneumatic(SdoClient& sdo, const std::string& who,
                                  std::vector<std::string>& report) {
  // The node's own watchdog (docs/can-protocol.md, "The pneumatic node's deadline"): without the
  // PC the valves close (the arm held), and only after the hold time do the exhausts vent slowly.
  writeAndVerifyU16(sdo, who, 0x2200, 0x01, config_.pneumatic_deadline_ms, "RPDO deadline", " ms");
  writeAndVerifyU16(sdo, who, 0x2200, 0x02, config_.pneumatic_hold_ms, "hold time", " ms");
  writeAndVerifyU16(sdo, who, 0x2200, 0x03, config_.pneumatic_vent_opening, "vent opening",
                    " (of 10000)");
  report.push_back(who + ": RPDO deadline " + std::to_string(config_.pneumatic_deadline_ms) +
                   " ms, then valves closed for " + std::to_string(config_.pneumatic_hold_ms) +
                   " ms, then vent at " + std::to_string(config_.pneumatic_vent_opening) +
                   " of 10000, read back");
}

void CanPlant::configureDrive(SdoClient& sdo, const std::string& who,
                              std::vector<std::string>& report) {
  checkSdo(who, sdo.writeU8(0x6060, 0x00, static_cast<std::uint8_t>(kModeCyclicSynchronousTorque)),
           "setting modes of operation 0x6060 to 10 (cyclic synchronous torque)");
  checkSdo(who, sdo.writeU32(0x60A9, 0x00, kSiUnitVelocityMilliRpm),
           "setting the velocity unit 0x60A9 to 0.001 rpm");
  // The second watchdog: RPDO1's deadline (CiA 301 0x1400:05, event timer as deadline
  // monitoring); the EPOS4 faults with 0x8250 "RPDO timeout" when no RPDO1 arrives in time.
  checkSdo(who, sdo.writeU16(0x1400, 0x05, config_.drive_rpdo_timeout_ms),
           "setting the RPDO1 timeout 0x1400:05");
  std::uint32_t rated_unm = 0;
  checkSdo(who, sdo.readU32(0x6076, 0x00, rated_unm), "reading the motor rated torque 0x6076");
  const double rated_nm = rated_unm * 1e-6;  // EPOS4: 0x6076 in uN m
  if (std::abs(rated_nm - config_.rated_torque_nm) > 0.01 * config_.rated_torque_nm) {
    char b[200];
    std::snprintf(b, sizeof b,
                  "%s: motor rated torque 0x6076 is %.4f N m, the profile's "
                  "motor_nominal_torque_nm is %.4f N m; target torques would be scaled wrongly",
                  who.c_str(), rated_nm, config_.rated_torque_nm);
    throw CanStartupError(b);
  }
  std::uint32_t mode = 0;
  checkSdo(who, sdo.readU32(0x6061, 0x00, mode), "reading modes of operation display 0x6061");
  if (static_cast<std::int8_t>(mode & 0xFF) != kModeCyclicSynchronousTorque) {
    throw CanStartupError(who + ": modes of operation display 0x6061 is " +
                          std::to_string(static_cast<int>(static_cast<std::int8_t>(mode & 0xFF))) +
                          ", expected 10 (CST)");
  }
  configureDriveLimits(sdo, who, report);
  report.push_back(who + ": CST mode, rated torque " + std::to_string(rated_nm) +
                   " N m, RPDO timeout " + std::to_string(config_.drive_rpdo_timeout_ms) + " ms");
}

void CanPlant::configureNode(BusLink& link, const CanNodeConfig& node, bool is_drive,
                             std::vector<std::string>& report) {
  SdoClient sdo(link, node.node_id, node.sdo_timeout_ns);
  const std::string who = whoIs(node);
  std::vector<std::uint8_t> name;
  checkSdo(who, sdo.upload(0x1008, 0x00, name), "reading the device name 0x1008");
  report.push_back(who + ": device name \"" + std::string(name.begin(), name.end()) + "\"");
  checkSdo(who, sdo.writeU16(0x1017, 0x00, node.heartbeat_period_ms),
           "setting the heartbeat producer time 0x1017");
  mapPdos(sdo, who, node.rpdos, 0x1400, 0x1600, "RPDO");
  mapPdos(sdo, who, node.tpdos, 0x1800, 0x1A00, "TPDO");
  if (is_drive) {
    configureDrive(sdo, who, report);
  } else {
    configurePneumatic(sdo, who, report);
  }
  report.push_back(who + ": " + std::to_string(node.rpdos.size()) + " RPDO(s), " +
                   std::to_string(node.tpdos.size()) + " TPDO(s) mapped, heartbeat " +
                   std::to_string(node.heartbeat_period_ms) + " ms");
}

void CanPlant::resetNode(BusLink& link, const CanNodeConfig& node,
                         std::vector<std::string>& report) {
  const std::string who = whoIs(node);
  if (!link.send(encodeNmt(NmtCommand::kResetNode, node.node_id))) {
    throw CanStartupError("cannot send NMT reset node to the " + who + " on " +
                          config_.interface_name);
  }
  const std::uint32_t hb = kHeartbeatBase + node.node_id;
  CanFrame f;
  const bool booted = link.waitFor(
      node.boot_timeout_ns,
      [hb](const CanFrame& c) {
        return c.id == hb && c.dlc == 1 && c.data[0] == 0 && c.flags == 0;
      },
      f);
  if (!booted) {
    throw CanStartupError(who + " absent: no boot-up message within " +
                          std::to_string(node.boot_timeout_ns / 1'000'000) +
                          " ms after NMT reset node (check power, wiring, node ID and bit rate)");
  }
  report.push_back(who + ": boot-up after reset node");
}

void CanPlant::startNode(BusLink& link, const CanNodeConfig& node,
                         std::vector<std::string>& report) {
  (void)link.send(encodeNmt(NmtCommand::kStart, node.node_id));
  const std::uint32_t hb = kHeartbeatBase + node.node_id;
  CanFrame f;
  const bool up = link.waitFor(
      node.heartbeat_timeout_ns,
      [hb](const CanFrame& c) {
        return c.id == hb && c.dlc == 1 && c.data[0] == 0x05 && c.flags == 0;
      },
      f);
  const std::string who = whoIs(node);
  if (!up) {
    throw CanStartupError(who + ": no heartbeat in NMT operational within " +
                          std::to_string(node.heartbeat_timeout_ns / 1'000'000) +
                          " ms after NMT start");
  }
  dispatch(f, false);
  report.push_back(who + ": operational");
}

void CanPlant::firstExchange(std::vector<std::string>& report) {
  // Drive disabled and valves closed, so that the first read() has data.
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
      return;
    }
    if (s == core::ExchangeStatus::kFault)
      throw CanStartupError("first exchange failed: " + faultText());
  }
  throw CanStartupError("no complete set of TPDOs after 100 SYNCs: the nodes do not answer SYNC");
}

std::vector<std::string> CanPlant::start() {
  std::vector<std::string> report;
  report.push_back(describeBusLoad(config_.bus_frames, config_.bitrate_bit_s));
  running_ = false;
  BusLink link(channel_, clock_, peer_);
  link.setObserver([this](const CanFrame& f) { dispatch(f, false); });
  link.setTap([this](const CanFrame& f) { record(f); });
  const CanNodeConfig* nodes[2] = {&config_.drive, &config_.pneumatic};
  for (const CanNodeConfig* n : nodes) resetNode(link, *n, report);
  configureNode(link, config_.drive, true, report);
  configureNode(link, config_.pneumatic, false, report);
  for (const CanNodeConfig* n : nodes) startNode(link, *n, report);
  running_ = true;
  firstExchange(report);
  return report;
}

}  // namespace hybridarm::device::can
