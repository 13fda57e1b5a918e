#pragma once
/// The CAN section of the device profile ("can" in the JSON, optional): interface, bitrate, the
/// nodes' IDs, their PDO mappings and the timeouts (docs/can-protocol.md). Parsed and checked for
/// form by core::parseProfile (ranges, unique IDs and COB-IDs, PDO length); what the objects mean
/// and whether every object the CAN plant needs is mapped is checked by device/can's
/// validateCanProfile() before anything is sent. Not real-time: read at start-up.

#include <cstdint>
#include <string>
#include <vector>

namespace hybridarm::core {

/// One object mapped into a PDO: CiA 301 mapping entry (index, sub-index, length in bits).
struct PdoEntry {
  std::uint16_t index = 0;
  std::uint8_t subindex = 0;
  std::uint8_t bits = 0;  ///< 8, 16 or 32
};

/// A PDO: its COB-ID and the objects in frame order (little-endian, packed, CiA 301 7.4.7).
struct PdoProfile {
  std::uint32_t cob_id = 0;
  std::vector<PdoEntry> entries;
};

/// One CANopen node on the bus.
struct CanNodeProfile {
  int node_id = 0;                ///< 1..127
  int heartbeat_period_ms = 0;    ///< written to the node's 0x1017 (producer heartbeat time)
  int heartbeat_timeout_ms = 0;   ///< the master's consumer timeout for this node
  int boot_timeout_ms = 0;        ///< wait for the boot-up message after a reset node
  int sdo_timeout_ms = 0;         ///< per SDO request
  std::vector<PdoProfile> rpdos;  ///< master -> node, in 0x1400/0x1600 order
  std::vector<PdoProfile> tpdos;  ///< node -> master, in 0x1800/0x1A00 order
};

struct CanProfile {
  std::string interface_name;        ///< SocketCAN interface, e.g. "can0"
  int bitrate_bit_s = 0;             ///< one of the CiA 301 bit rates
  std::uint32_t sync_cob_id = 0x80;  ///< CiA 301 0x1005
  int response_wait_us = 0;          ///< read(): bounded wait for the TPDOs answering a SYNC
  int drive_rpdo_timeout_ms = 0;     ///< the drive's own watchdog on RPDO1 (0x1400:05)
  CanNodeProfile drive;              ///< the CiA 402 motor drive (EPOS4)
  CanNodeProfile pneumatic;          ///< the pneumatic node: valves, pressures, joint encoder
};

}  // namespace hybridarm::core
