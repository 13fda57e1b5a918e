#pragma once
/// The emulated pneumatic node's own watchdog (#16, docs/can-protocol.md "The pneumatic node's
/// deadline"): no RPDO for the deadline (0x2200:01) -> every valve closed, the arm held by the air
/// in the muscles; the hold time (0x2200:02) later both exhausts at the vent opening (0x2200:03).
/// It runs from the first RPDO after an NMT command and follows the master again at the next one.
/// Times on the bus clock [ns]. Thread: its node's. noexcept, allocates nothing.

#include <array>
#include <cstdint>

namespace hybridarm::device::can {

/// The pneumatic node's state without the PC.
enum class PneumaticWatchdog : std::uint8_t { kCommanded, kHolding, kVenting };

class PneumaticDeadline {
 public:
  /// Openings 0..10000: inlet a, exhaust a, inlet b, exhaust b.
  using Openings = std::array<std::int64_t, 4>;

  /// An NMT command for the node: the deadline waits for the next RPDO.
  void restart() noexcept;
  /// A valid RPDO at `now_ns`: the node follows the master (again).
  void onRpdo(std::int64_t now_ns) noexcept;
  /// Advances the state at `now_ns` (node operational) with 0x2200:01 and :02 [ms]; 0 ms: off.
  void check(std::int64_t now_ns, std::uint32_t deadline_ms, std::uint32_t hold_ms) noexcept;
  /// What the valves get: the command, all closed, or the exhausts at `vent_opening`.
  [[nodiscard]] Openings apply(const Openings& commanded, std::int64_t vent_opening) const noexcept;

  [[nodiscard]] PneumaticWatchdog state() const noexcept { return state_; }
  [[nodiscard]] std::int64_t lastRpdoNs() const noexcept { return last_rpdo_ns_; }
  [[nodiscard]] std::int64_t closedNs() const noexcept { return closed_ns_; }  ///< 0: not yet
  [[nodiscard]] std::int64_t ventNs() const noexcept { return vent_ns_; }      ///< 0: not yet

 private:
  PneumaticWatchdog state_ = PneumaticWatchdog::kCommanded;
  bool armed_ = false;  // an RPDO arrived since the last NMT command
  std::int64_t last_rpdo_ns_ = 0;
  std::int64_t closed_ns_ = 0;
  std::int64_t vent_ns_ = 0;
};

}  // namespace hybridarm::device::can
