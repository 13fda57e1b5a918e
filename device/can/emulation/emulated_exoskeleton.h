#pragma once
/// The exoskeleton's two CAN nodes emulated over a CanChannel and backed by a SimulatedPlant: the
/// EPOS4 drive (CiA 402 state machine, CST mode, RPDO1 deadline watchdog, EMCY) and the pneumatic
/// node (valves in, pressures and the joint encoder out). Each SYNC applies the last RPDOs, steps
/// the simulated plant by one period and sends the TPDOs — the same timing as SimulatedPlant's
/// write() then read(). Faults are injected through `faults()` (atomics, any thread).
/// Thread: service() on one thread (the master's, synchronously, or the emulation's own);
/// after start-up it allocates nothing and takes no lock.

#include <array>
#include <atomic>
#include <cstdint>

#include "device/can/canopen/bus_link.h"
#include "device/can/canopen/can_bus_config.h"
#include "device/can/canopen/cia402.h"
#include "device/can/emulation/emulated_node.h"
#include "device/can/emulation/pneumatic_deadline.h"
#include "device/sim/simulated_plant.h"

namespace hybridarm::device::can {

/// Faults to inject. Counters count SYNCs; codes are consumed when acted on.
struct EmulationFaults {
  std::atomic<bool> drive_silent{false};
  std::atomic<bool> pneumatic_silent{false};
  std::atomic<std::uint16_t> drive_fault_code{0};     ///< drive trips with this EPOS4 code + EMCY
  std::atomic<std::uint16_t> drive_emcy_code{0};      ///< an EMCY from the drive without a fault
  std::atomic<std::uint16_t> pneumatic_emcy_code{0};  ///< an EMCY from the pneumatic node
  std::atomic<bool> bus_off{false};                   ///< an error frame CAN_ERR_BUSOFF on the bus
  std::atomic<bool> bus_down{false};                  ///< the nodes receive nothing from the master
  std::atomic<int> late_syncs{0};                     ///< answers held until the next service()
  std::atomic<int> malformed_syncs{0};                ///< drive TPDO1 with a wrong DLC
  std::atomic<int> unexpected_syncs{0};               ///< extra frames nobody expects, per SYNC
  std::atomic<int> stuck_valve{-1};             ///< 0 inlet a, 1 exhaust a, 2 inlet b, 3 exhaust b
  std::atomic<std::uint16_t> stuck_opening{0};  ///< the stuck valve's opening, 0..10000
  std::atomic<std::uint16_t> leak_a{0};         ///< extra exhaust opening of bundle a, 0..10000
  std::atomic<std::uint16_t> leak_b{0};
  /// The pneumatic node keeps reporting the joint angle it had (a frozen encoder); the drive's
  /// 0x6064 goes on following the motor (#16).
  std::atomic<bool> freeze_joint_angle{false};
  /// The e-stop contact wired to the pneumatic node is pressed (0x2100:04 bit 0) (#16).
  std::atomic<bool> estop_contact{false};
};

/// When the nodes' own watchdogs acted, on the bus clock [ns] (0: not yet), for the tests (#16).
struct DeadlineEvents {
  std::int64_t drive_last_rpdo_ns = 0;
  std::int64_t pneumatic_last_rpdo_ns = 0;
  std::int64_t drive_fault_ns = 0;    ///< the drive entered fault (power stage off), any code
  std::int64_t valves_closed_ns = 0;  ///< the pneumatic deadline closed every valve
  std::int64_t vent_ns = 0;           ///< the hold time ran out: the exhausts vent slowly
};

struct EmulationCounters {
  std::uint64_t syncs = 0;
  std::uint64_t rpdos = 0;
  std::uint64_t bad_rpdos = 0;
  std::uint64_t frames_in = 0;
};

class EmulatedExoskeleton final : public BusPeer {
 public:
  /// `config`: the bus as the master sees it (node IDs, SYNC COB-ID); the emulated drive reports
  /// the profile's rated torque in 0x6076. The plant's joint 0 is the one on the bus.
  EmulatedExoskeleton(const CanBusConfig& config, SimulatedPlant& plant, CanChannel& channel,
                      BusClock& clock);

  void service() noexcept override;
  /// For a node thread on the wall clock: waits up to `timeout` for a frame, then services.
  void serviceWaiting(std::chrono::nanoseconds timeout) noexcept;

  EmulationFaults& faults() noexcept { return faults_; }
  [[nodiscard]] EmulatedNode& drive() noexcept { return drive_node_; }
  [[nodiscard]] EmulatedNode& pneumatic() noexcept { return pneu_node_; }
  [[nodiscard]] Cia402State driveState() const noexcept { return cia402_.state(); }
  [[nodiscard]] EmulationCounters counters() const noexcept { return counters_; }
  [[nodiscard]] const core::SensorFrame& lastFrame() const noexcept { return frame_; }
  /// A snapshot of when the watchdogs acted.
  [[nodiscard]] DeadlineEvents deadlineEvents() const noexcept;
  [[nodiscard]] PneumaticWatchdog pneumaticWatchdog() const noexcept {
    return pneu_deadline_.state();
  }
  /// Plant steps made without a SYNC (the arm moving on while the master is silent).
  [[nodiscard]] std::uint64_t stepsWithoutSync() const noexcept { return steps_without_sync_; }

 private:
  void handle(const CanFrame& f) noexcept;
  void onSync() noexcept;
  void stepPlant(bool drive_op, bool pneu_op) noexcept;
  void checkDeadlines(std::int64_t now) noexcept;
  void stepWithoutSync(std::int64_t now) noexcept;
  [[nodiscard]] double deliveredTorqueNm() const noexcept;
  void applyControlword() noexcept;
  [[nodiscard]] core::CommandFrame commandFromRpdos(bool drive_op, bool pneu_op) const noexcept;
  void fillTpdoSignals() noexcept;
  void sendTpdos(bool drive_op, bool pneu_op) noexcept;
  void sendStrayFrames() noexcept;
  void enterFault(std::uint16_t code) noexcept;
  /// An EMCY from `node` with `code` and its error register.
  static void sendEmcy(EmulatedNode& node, std::uint16_t code) noexcept;
  void injectEvents() noexcept;
  void emit(EmulatedNode& node, const CanFrame& f, bool hold) noexcept;

  std::uint32_t sync_cob_id_;
  SimulatedPlant& plant_;
  CanChannel& channel_;
  BusClock& clock_;
  double rated_torque_nm_;
  EmulatedNode drive_node_;
  EmulatedNode pneu_node_;
  Cia402Drive cia402_;
  std::uint16_t error_code_ = 0;
  RawSignals raw_{};
  std::int64_t last_rpdo1_ns_ = 0;
  std::int64_t period_ns_;
  std::int64_t last_step_ns_ = 0;  // 0: no SYNC since the start (the plant waits)
  std::int64_t drive_fault_ns_ = 0;
  PneumaticDeadline pneu_deadline_;
  std::uint64_t steps_without_sync_ = 0;
  core::SensorFrame frame_{};
  EmulationFaults faults_;
  EmulationCounters counters_;
  struct Held {
    EmulatedNode* node;
    CanFrame frame;
  };
  std::array<Held, 16> held_{};
  std::size_t held_count_ = 0;
};

}  // namespace hybridarm::device::can
