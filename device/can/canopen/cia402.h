#pragma once
/// The CiA 402 power drive state machine as the EPOS4 implements it (CiA 402-2 6.2, EPOS4
/// Firmware Specification "Device Control"): the state from the statusword 0x6041, the controlword
/// 0x6040 that moves the drive towards the state the supervisor wants, and the drive's side of it
/// for the emulated drive. Pure functions and a small value class; noexcept, no allocation.

#include <cstdint>
#include <string_view>

#include "core/plant/plant.h"

namespace hybridarm::device::can {

enum class Cia402State : std::uint8_t {
  kNotReadyToSwitchOn,
  kSwitchOnDisabled,
  kReadyToSwitchOn,
  kSwitchedOn,
  kOperationEnabled,
  kQuickStopActive,
  kFaultReactionActive,
  kFault,
};

// Controlword commands (CiA 402-2 Table 5: bits 7, 3, 2, 1, 0).
inline constexpr std::uint16_t kCwShutdown = 0x0006;
inline constexpr std::uint16_t kCwSwitchOn = 0x0007;
inline constexpr std::uint16_t kCwEnableOperation = 0x000F;
inline constexpr std::uint16_t kCwDisableVoltage = 0x0000;
inline constexpr std::uint16_t kCwQuickStop = 0x0002;
inline constexpr std::uint16_t kCwFaultReset = 0x0080;  ///< acts on the rising edge of bit 7

inline constexpr std::int8_t kModeCyclicSynchronousTorque = 10;  ///< 0x6060 / 0x6061

/// The state a statusword encodes (CiA 402-2 Table 30: bits 6, 5, 3, 2, 1, 0).
[[nodiscard]] Cia402State stateFromStatusword(std::uint16_t statusword) noexcept;
/// The statusword of a state (bits 0..6; bit 4 "voltage enabled" set when the power stage has
/// voltage, bit 9 "remote" always as the EPOS4 reports it).
[[nodiscard]] std::uint16_t statuswordOf(Cia402State state) noexcept;
[[nodiscard]] std::string_view cia402StateName(Cia402State state) noexcept;
/// The plant interface's summary of a state.
[[nodiscard]] core::DriveState driveStateOf(Cia402State state) noexcept;

/// The master's side: one controlword per cycle from the wanted enable and the last statusword.
/// enable: shutdown -> switch on -> enable operation, one transition per cycle; from quick stop
/// active via disable voltage. disable: shutdown (power stage off) from every state but fault;
/// in fault, a fault reset edge (0x0000, 0x0080 alternately) — the supervisor has latched the fault
/// from the statusword already, so clearing the drive's fault loses nothing (docs/can-protocol.md).
class Cia402Master {
 public:
  [[nodiscard]] std::uint16_t controlword(bool enable, Cia402State state) noexcept;
  /// Whether the target torque may be applied this cycle (operation enabled and wanted).
  [[nodiscard]] static bool torqueAllowed(bool enable, Cia402State state) noexcept {
    return enable && state == Cia402State::kOperationEnabled;
  }

 private:
  bool reset_high_ = false;
};

/// The drive's side (the emulated EPOS4): applies a controlword to its state.
/// fault(): enters Fault (through Fault reaction active, which the EPOS4 leaves at once in torque
/// mode) until a fault reset edge.
class Cia402Drive {
 public:
  void applyControlword(std::uint16_t controlword) noexcept;
  void fault() noexcept { state_ = Cia402State::kFault; }
  void powerOn() noexcept {
    state_ = Cia402State::kSwitchOnDisabled;
    last_cw_ = 0;
  }
  [[nodiscard]] Cia402State state() const noexcept { return state_; }
  [[nodiscard]] std::uint16_t statusword() const noexcept { return statuswordOf(state_); }

 private:
  Cia402State state_ = Cia402State::kSwitchOnDisabled;
  std::uint16_t last_cw_ = 0;
};

}  // namespace hybridarm::device::can
