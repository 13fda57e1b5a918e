#pragma once
/// One emulated CANopen node (CiA 301 slave): NMT state machine with the boot-up message, an object
/// dictionary with an SDO server (expedited and segmented, abort codes), heartbeat producer
/// (0x1017), and the PDO communication and mapping parameters (0x1400/0x1600, 0x1800/0x1A00) that
/// the master writes at start-up and from which the PDO layouts are built. What the node does with
/// its process data is its owner's (EmulatedExoskeleton).
/// Thread: one owner; handle*() and tick() are noexcept. After start-up (no SDO traffic) nothing
/// allocates; SDO transfers may (set-up only).

#include <array>
#include <atomic>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "device/can/canopen/bus_link.h"
#include "device/can/canopen/canopen_codec.h"
#include "device/can/canopen/pdo_map.h"

namespace hybridarm::device::can {

struct OdEntry {
  std::uint8_t size = 4;  ///< bytes; 0 for a visible string / domain (segmented)
  bool writable = true;
  std::uint32_t value = 0;
  std::string text;
  std::vector<std::uint32_t> allowed;  ///< when not empty: the only values a download may write
};

class EmulatedNode {
 public:
  EmulatedNode(std::uint8_t node_id, NodeRole role, std::string device_name, CanChannel& channel,
               BusClock& clock);

  [[nodiscard]] std::uint8_t nodeId() const noexcept { return node_id_; }
  [[nodiscard]] NmtState nmtState() const noexcept { return state_; }
  [[nodiscard]] bool operational() const noexcept { return state_ == NmtState::kOperational; }

  /// Adds or replaces an object (set-up).
  void define(std::uint16_t index, std::uint8_t sub, OdEntry entry);
  [[nodiscard]] std::uint32_t value(std::uint16_t index, std::uint8_t sub) const noexcept;

  /// NMT command for this node (or all): true if it was for us. A reset sends the boot-up message.
  bool handleNmt(const NmtRequest& request) noexcept;
  /// An SDO request addressed to this node.
  void handleSdo(const CanFrame& frame) noexcept;
  /// Heartbeat producer at the clock's time.
  void tick() noexcept;
  /// Sends a frame unless the node is silent; true if sent.
  bool send(const CanFrame& frame) noexcept;

  /// The enabled PDOs (COB-ID bit 31 clear, mapping valid).
  [[nodiscard]] const std::vector<PdoLayout>& rpdos() const noexcept { return rpdo_layouts_; }
  [[nodiscard]] const std::vector<PdoLayout>& tpdos() const noexcept { return tpdo_layouts_; }
  /// RPDO1's event timer 0x1400:05 [ms] (the deadline watchdog), 0: off.
  [[nodiscard]] std::uint16_t rpdo1TimeoutMs() const noexcept;

  /// Fault injection (any thread): the node sends nothing; its SDO server does not answer; writes
  /// to this index abort with 0x06090030; writes to sdo_ignore_index are acknowledged, not kept.
  std::atomic<bool> silent{false};
  std::atomic<bool> sdo_silent{false};
  std::atomic<std::uint32_t> sdo_abort_index{0};
  /// Writes to this index are acknowledged but not kept (a node that ignores a setting).
  std::atomic<std::uint32_t> sdo_ignore_index{0};

 private:
  static std::uint32_t key(std::uint16_t index, std::uint8_t sub) noexcept {
    return (static_cast<std::uint32_t>(index) << 8) | sub;
  }
  void resetCommunication();
  void rebuildPdos();
  /// 0 or an abort code: the node refuses this value for that object.
  [[nodiscard]] std::uint32_t checkWrite(std::uint16_t index, std::uint8_t sub,
                                         std::uint32_t v) const noexcept;
  // SDO server steps (CiA 301 7.2.4.3); they may allocate (the dictionary's strings).
  void initiateDownload(const SdoMessage& req);
  void downloadSegment(const SdoMessage& req);
  void initiateUpload(const SdoMessage& req);
  void uploadSegment(const SdoMessage& req);
  void respond(const SdoMessage& m) noexcept;
  void abort(std::uint16_t index, std::uint8_t sub, std::uint32_t code) noexcept;

  std::uint8_t node_id_;
  NodeRole role_;
  std::string device_name_;
  CanChannel& channel_;
  BusClock& clock_;
  NmtState state_ = NmtState::kPreOperational;
  std::map<std::uint32_t, OdEntry> od_;
  std::map<std::uint32_t, OdEntry> defaults_;
  std::vector<PdoLayout> rpdo_layouts_;
  std::vector<PdoLayout> tpdo_layouts_;
  std::int64_t next_heartbeat_ns_ = 0;
  // SDO server transfer in progress.
  enum class Transfer : std::uint8_t { kNone, kUpload, kDownload } transfer_ = Transfer::kNone;
  std::uint16_t t_index_ = 0;
  std::uint8_t t_sub_ = 0;
  bool t_toggle_ = false;
  std::string t_data_;
  std::size_t t_pos_ = 0;
  std::size_t t_size_ = 0;
};

}  // namespace hybridarm::device::can
