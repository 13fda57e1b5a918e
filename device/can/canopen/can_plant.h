#pragma once
/// The exoskeleton over CANopen: a core::Plant whose write() sends the RPDOs (drive controlword and
/// target torque, valve openings) and then SYNC, and whose read() collects the TPDOs answering that
/// SYNC within a bounded wait (drive statusword, torque, velocity, position, error code; pressures
/// and joint angle from the pneumatic node). Heartbeats, EMCY and error frames are handled on the
/// way. Protocol: docs/can-protocol.md. Units SI at the interface (rad, N m, kPa gauge); scaling
/// to the objects' units happens here.
/// Thread: one owner. start() is set-up (blocks, allocates, throws CanStartupError); read() and
/// write() are real-time safe: noexcept, no allocation, no lock, no I/O but the channel's.
/// counters() and faultText() may be called from any thread (atomics; faultText() allocates).

#include <array>
#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/plant/plant.h"
#include "core/profile/device_profile.h"
#include "device/can/canopen/bus_link.h"
#include "device/can/canopen/can_bus_config.h"
#include "device/can/canopen/canopen_codec.h"
#include "device/can/canopen/cia402.h"
#include "device/can/canopen/pdo_map.h"
#include "device/can/transport/candump_recorder.h"

namespace hybridarm::device::can {

/// Start-up failed: what() names the node, the step and the cause (SDO abort with its text, SDO
/// timeout, node absent, ...).
class SdoClient;

class CanStartupError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CanPlantCounters {
  std::uint64_t syncs = 0;
  std::uint64_t reads_ok = 0;
  std::uint64_t reads_late = 0;
  std::uint64_t reads_missed = 0;
  std::uint64_t reads_fault = 0;
  std::uint64_t late_tpdos = 0;         ///< TPDOs that arrived after their read's wait
  std::uint64_t malformed_frames = 0;   ///< a known COB-ID with the wrong DLC or content
  std::uint64_t unexpected_frames = 0;  ///< a COB-ID the master does not expect
  std::uint64_t error_frames = 0;
  std::uint64_t send_failures = 0;
  std::uint64_t emcy_frames = 0;
  std::uint64_t unsupported_commands = 0;  ///< bundle set-point mode: the node has valves only
};

/// Why the link is down or the device faulted (bits, in CanPlant::linkFaults()).
enum CanLinkFault : std::uint32_t {
  kLinkBusOff = 1U << 0,
  kLinkDriveHeartbeat = 1U << 1,
  kLinkPneumaticHeartbeat = 1U << 2,
  kLinkDriveNotOperational = 1U << 3,
  kLinkPneumaticNotOperational = 1U << 4,
  kLinkPneumaticEmcy = 1U << 5,
  kLinkIoError = 1U << 6,
};

class CanPlant final : public core::Plant {
 public:
  /// Checks the profile's "can" section (throws core::ProfileError) before anything is sent.
  /// `peer`: emulated nodes serviced in this thread (nullptr on a real bus).
  CanPlant(const core::DeviceProfile& profile, double period_s, CanChannel& channel,
           BusClock& clock, BusPeer* peer = nullptr);

  /// Resets both nodes, configures them by SDO, starts them and makes a first exchange so that
  /// read() has data. Returns the report, one line per step. Throws CanStartupError.
  std::vector<std::string> start();

  [[nodiscard]] std::string_view name() const noexcept override { return config_.interface_name; }
  [[nodiscard]] std::size_t jointCount() const noexcept override { return 1; }
  [[nodiscard]] double periodSeconds() const noexcept override { return config_.period_s; }
  core::ExchangeStatus read(core::SensorFrame& out) noexcept override;
  core::ExchangeStatus write(const core::CommandFrame& in) noexcept override;

  /// Every frame sent and received from now on goes to `recorder` (candump log next to the
  /// session; nullptr: none). Set-up: call it before start() or between sessions, never while the
  /// loop runs. The recorder stamps the frames with CLOCK_REALTIME as it queues them.
  void setRecorder(CandumpRecorder* recorder) noexcept { recorder_ = recorder; }

  [[nodiscard]] const CanBusConfig& config() const noexcept { return config_; }
  [[nodiscard]] CanPlantCounters counters() const noexcept;
  [[nodiscard]] std::uint32_t linkFaults() const noexcept {
    return link_faults_.load(std::memory_order_relaxed);
  }
  /// The last EMCY of each node (0: none or reset).
  [[nodiscard]] std::uint16_t lastDriveEmcy() const noexcept {
    return drive_emcy_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] std::uint16_t lastPneumaticEmcy() const noexcept {
    return pneu_emcy_.load(std::memory_order_relaxed);
  }
  /// Plain-language description of the present link faults and EMCYs ("" when all is well).
  [[nodiscard]] std::string faultText() const;

 private:
  struct Counter {
    std::atomic<std::uint64_t> v{0};
    void bump() noexcept {
      v.store(v.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    }
    [[nodiscard]] std::uint64_t get() const noexcept { return v.load(std::memory_order_relaxed); }
  };

  void dispatch(const CanFrame& f, bool in_window) noexcept;
  void record(const CanFrame& f) noexcept;
  // The cycle (can_plant.cpp).
  void receiveAnswers(bool poll_only) noexcept;
  [[nodiscard]] std::uint32_t linkFaults(std::int64_t now) const noexcept;
  // The start-up (can_plant_startup.cpp).
  void resetNode(BusLink& link, const CanNodeConfig& node, std::vector<std::string>& report);
  void configureNode(BusLink& link, const CanNodeConfig& node, bool is_drive,
                     std::vector<std::string>& report);
  void configureDrive(SdoClient& sdo, const std::string& who, std::vector<std::string>& report);
  void configureDriveLimits(SdoClient& sdo, const std::string& who,
                            std::vector<std::string>& report);
  void configurePneumatic(SdoClient& sdo, const std::string& who, std::vector<std::string>& report);
  void startNode(BusLink& link, const CanNodeConfig& node, std::vector<std::string>& report);
  void firstExchange(std::vector<std::string>& report);
  void fillSensors(core::SensorFrame& frame) const noexcept;

  CanBusConfig config_;
  CanChannel& channel_;
  BusClock& clock_;
  BusPeer* peer_;
  CandumpRecorder* recorder_ = nullptr;
  std::int64_t period_ns_ = 0;

  RawSignals raw_{};
  std::uint32_t expected_mask_ = 0;  // bit i: drive TPDO i; bit 4 + i: pneumatic TPDO i
  std::uint32_t received_mask_ = 0;
  bool late_since_read_ = false;
  bool statusword_seen_ = false;
  bool position_mapped_ = false;  // 0x6064 in a drive TPDO: the encoder cross-check runs
  bool bus_off_ = false;
  bool io_error_ = false;
  std::int64_t sync_time_ns_ = 0;
  std::int64_t last_hb_ns_[2] = {0, 0};
  NmtState nmt_state_[2] = {NmtState::kBootUp, NmtState::kBootUp};
  bool running_ = false;  // after start(): heartbeats are supervised
  std::uint64_t sequence_ = 0;
  Cia402Master master_;
  core::SensorFrame last_frame_{};

  std::atomic<std::uint32_t> link_faults_{0};
  std::atomic<std::uint16_t> drive_emcy_{0};
  std::atomic<std::uint16_t> pneu_emcy_{0};
  Counter syncs_, ok_, late_, missed_, fault_, late_tpdos_, malformed_, unexpected_, error_frames_,
      send_failures_, emcys_, unsupported_;
};

}  // namespace hybridarm::device::can
