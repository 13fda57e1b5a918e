#include "device/can/canopen/can_bus_config.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace hybridarm::device::can {
namespace {

CanNodeConfig makeNode(const core::CanNodeProfile& n, NodeRole role, const std::string& path,
                       const char* name) {
  CanNodeConfig c;
  c.node_id = static_cast<std::uint8_t>(n.node_id);
  c.name = name;
  c.heartbeat_period_ms = static_cast<std::uint16_t>(n.heartbeat_period_ms);
  c.heartbeat_timeout_ns = static_cast<std::int64_t>(n.heartbeat_timeout_ms) * 1'000'000;
  c.boot_timeout_ns = static_cast<std::int64_t>(n.boot_timeout_ms) * 1'000'000;
  c.sdo_timeout_ns = static_cast<std::int64_t>(n.sdo_timeout_ms) * 1'000'000;
  for (std::size_t i = 0; i < n.rpdos.size(); ++i) {
    c.rpdos.push_back(makeLayout(n.rpdos[i], role, PdoDirection::kRpdo,
                                 path + ".rpdos[" + std::to_string(i) + "]"));
  }
  for (std::size_t i = 0; i < n.tpdos.size(); ++i) {
    c.tpdos.push_back(makeLayout(n.tpdos[i], role, PdoDirection::kTpdo,
                                 path + ".tpdos[" + std::to_string(i) + "]"));
  }
  // Every object the plant needs mapped, none twice (a PDO maps an object once in CAN plant terms).
  std::array<int, kSignalCount> seen{};
  for (const auto* list : {&c.rpdos, &c.tpdos}) {
    for (const auto& l : *list) {
      for (std::uint8_t k = 0; k < l.count; ++k) {
        const auto s = static_cast<std::size_t>(l.slots[k].signal);
        if (++seen[s] > 1) {
          const ObjectInfo& o = objectOf(l.slots[k].signal);
          char b[16];
          std::snprintf(b, sizeof b, "0x%04X:%02X", o.index, o.subindex);
          throw core::ProfileError(
              path, path + ": object " + b + " (" + std::string(o.name) + ") is mapped twice");
        }
      }
    }
  }
  for (std::size_t s = 0; s < kSignalCount; ++s) {
    const ObjectInfo& o = objectOf(static_cast<Signal>(s));
    if (o.node == role && o.required && seen[s] == 0) {
      char b[16];
      std::snprintf(b, sizeof b, "0x%04X:%02X", o.index, o.subindex);
      throw core::ProfileError(path, path + ": object " + b + " (" + std::string(o.name) +
                                         ") must be mapped into a" +
                                         (o.direction == PdoDirection::kRpdo ? "n RPDO" : " TPDO") +
                                         ", the CAN plant needs it every cycle");
    }
  }
  return c;
}

/// 0x6072 / 0x6073 from the drive train: the motor torque the simulation's drive delivers at most
/// (peak torque, and what the gearhead may pass). The current limit is the same fraction of the
/// rated current as the torque limit is of the rated torque (Q = kt I).
void setDriveLimits(const core::DriveTrainParams& d, CanBusConfig& c) {
  const double max_nm = std::min(d.motor_peak_torque_nm, d.gearheadLimitedMotorTorqueNm());
  const double per_mille = std::round(max_nm / d.motor_nominal_torque_nm * 1000.0);
  c.drive_max_torque_per_mille = static_cast<std::uint16_t>(std::clamp(per_mille, 1.0, 65535.0));
  c.drive_max_current_per_mille = c.drive_max_torque_per_mille;
}

/// The bus's frames (SYNC, every PDO once per period, the two heartbeats at their rate) and
/// their load at `bitrate_bit_s` (bus_load.h); a load above kMaxBusLoad is refused by name.
void setBusLoad(int bitrate_bit_s, CanBusConfig& c) {
  const double rate = 1.0 / c.period_s;
  c.bus_frames.push_back({"SYNC", 0, false, false, rate});
  for (const auto* n : {&c.drive, &c.pneumatic}) {
    for (std::size_t i = 0; i < n->rpdos.size(); ++i) {
      c.bus_frames.push_back(
          {n->name + " RPDO" + std::to_string(i + 1), n->rpdos[i].dlc, false, false, rate});
    }
    for (std::size_t i = 0; i < n->tpdos.size(); ++i) {
      c.bus_frames.push_back(
          {n->name + " TPDO" + std::to_string(i + 1), n->tpdos[i].dlc, false, false, rate});
    }
    c.bus_frames.push_back(
        {n->name + " heartbeat", 1, false, false, 1000.0 / n->heartbeat_period_ms});
  }
  c.bus_load = busLoad(c.bus_frames, bitrate_bit_s);
  if (c.bus_load > kMaxBusLoad) {
    throw core::ProfileError("can.bitrate_bit_s",
                             "can.bitrate_bit_s: value " + std::to_string(bitrate_bit_s) +
                                 " bit/s is too slow for the PDOs at " +
                                 std::to_string(static_cast<int>(rate)) +
                                 " Hz: " + describeBusLoad(c.bus_frames, bitrate_bit_s));
  }
}

}  // namespace

CanBusConfig makeCanBusConfig(const core::DeviceProfile& profile, double period_s) {
  if (!profile.can) {
    throw core::ProfileError("can",
                             profile.name +
                                 ": the profile has no \"can\" section; --plant can needs one "
                                 "(docs/can-protocol.md gives its fields)");
  }
  if (profile.joints.empty())
    throw core::ProfileError("joints", profile.name + ": no joint to drive");
  const core::CanProfile& p = *profile.can;
  CanBusConfig c;
  c.interface_name = p.interface_name;
  c.bitrate_bit_s = p.bitrate_bit_s;
  c.sync_cob_id = p.sync_cob_id;
  c.period_s = period_s;
  c.response_wait_ns = static_cast<std::int64_t>(p.response_wait_us) * 1000;
  c.drive_rpdo_timeout_ms = static_cast<std::uint16_t>(p.drive_rpdo_timeout_ms);
  c.drive = makeNode(p.drive, NodeRole::kDrive, "can.drive", "drive");
  c.pneumatic = makeNode(p.pneumatic, NodeRole::kPneumatic, "can.pneumatic_node", "pneumatic node");
  c.rated_torque_nm = profile.joints.front().params.drive_train.motor_nominal_torque_nm;
  const double period_ms = period_s * 1e3;
  // Three periods: one lost RPDO is tolerated, the third ends the hold of the last command.
  c.pneumatic_deadline_ms = static_cast<std::uint16_t>(std::max(2.0, std::ceil(3.0 * period_ms)));
  c.pneumatic_hold_ms = kPneumaticHoldMs;
  c.pneumatic_vent_opening = kPneumaticVentOpening;
  setDriveLimits(profile.joints.front().params.drive_train, c);
  if (p.response_wait_us * 1e-3 >= period_ms) {
    throw core::ProfileError("can.response_wait_us",
                             "can.response_wait_us: value " + std::to_string(p.response_wait_us) +
                                 " us is not shorter than the control period of " +
                                 std::to_string(period_ms) + " ms");
  }
  if (p.drive_rpdo_timeout_ms < 2.0 * period_ms) {
    throw core::ProfileError("can.drive_rpdo_timeout_ms",
                             "can.drive_rpdo_timeout_ms: value " +
                                 std::to_string(p.drive_rpdo_timeout_ms) +
                                 " ms is shorter than two control periods");
  }
  setBusLoad(p.bitrate_bit_s, c);
  return c;
}

}  // namespace hybridarm::device::can
