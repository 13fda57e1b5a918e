#pragma once
/// The profile's "can" section turned into what the master uses: PDO layouts resolved against the
/// known objects, every object the plant needs mapped exactly once, timeouts in ns, the scaling
/// constants, and the bus load of one control period. makeCanBusConfig() is the check that runs
/// before anything is sent. Not real-time; throws core::ProfileError (field, value, rule).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/profile/device_profile.h"
#include "device/can/canopen/pdo_map.h"
#include "device/can/transport/bus_load.h"

namespace hybridarm::device::can {

inline constexpr double kMaxBusLoad =
    kBusLoadLimit;  ///< issue #7: refuse a configuration above 80 %

struct CanNodeConfig {
  std::uint8_t node_id = 0;
  std::string name;  ///< "drive" / "pneumatic node", for messages
  std::vector<PdoLayout> rpdos;
  std::vector<PdoLayout> tpdos;
  std::uint16_t heartbeat_period_ms = 0;
  std::int64_t heartbeat_timeout_ns = 0;
  std::int64_t boot_timeout_ns = 0;
  std::int64_t sdo_timeout_ns = 0;
};

struct CanBusConfig {
  std::string interface_name;
  int bitrate_bit_s = 0;
  std::uint32_t sync_cob_id = 0x80;
  std::int64_t response_wait_ns = 0;
  std::uint16_t drive_rpdo_timeout_ms = 0;
  double period_s = 1e-3;
  CanNodeConfig drive;
  CanNodeConfig pneumatic;
  double rated_torque_nm = 0.0;  ///< 0x6076: the scale of 0x6071 and 0x6077
  /// The pneumatic node's own watchdog (#16), written at start-up: no RPDO for 0x2200:01 [ms]
  /// (3 control periods) -> every valve closed; after 0x2200:02 [ms] more, the exhausts open at
  /// 0x2200:03 (0..10000) for a slow vent.
  std::uint16_t pneumatic_deadline_ms = 0;
  std::uint16_t pneumatic_hold_ms = 0;
  std::uint16_t pneumatic_vent_opening = 0;
  /// The drive's own limits (#16), written at start-up and read back: 0x6072 max torque and
  /// 0x6073 max current, both in thousandths of the rated value (0x6076, 0x6075).
  std::uint16_t drive_max_torque_per_mille = 0;
  std::uint16_t drive_max_current_per_mille = 0;
  double bus_load = 0.0;                     ///< fraction of the bit rate, worst-case bit stuffing
  std::vector<PeriodicCanFrame> bus_frames;  ///< what the load was computed from
};

/// The pneumatic node's hold time before it vents, and its vent opening (docs/can-protocol.md).
inline constexpr std::uint16_t kPneumaticHoldMs = 2000;
inline constexpr std::uint16_t kPneumaticVentOpening = 200;  ///< 2 % of each exhaust valve

/// Validates and resolves. The joint driven over CAN is the profile's first joint.
[[nodiscard]] CanBusConfig makeCanBusConfig(const core::DeviceProfile& profile, double period_s);

}  // namespace hybridarm::device::can
