#include "device/can/canopen/cia402.h"

namespace hybridarm::device::can {

Cia402State stateFromStatusword(std::uint16_t sw) noexcept {
  if ((sw & 0x004F) == 0x0000) return Cia402State::kNotReadyToSwitchOn;
  if ((sw & 0x004F) == 0x0040) return Cia402State::kSwitchOnDisabled;
  if ((sw & 0x006F) == 0x0021) return Cia402State::kReadyToSwitchOn;
  if ((sw & 0x006F) == 0x0023) return Cia402State::kSwitchedOn;
  if ((sw & 0x006F) == 0x0027) return Cia402State::kOperationEnabled;
  if ((sw & 0x006F) == 0x0007) return Cia402State::kQuickStopActive;
  if ((sw & 0x004F) == 0x000F) return Cia402State::kFaultReactionActive;
  if ((sw & 0x004F) == 0x0008) return Cia402State::kFault;
  // Bit patterns CiA 402 does not define count as a fault: the drive cannot be trusted.
  return Cia402State::kFault;
}

std::uint16_t statuswordOf(Cia402State s) noexcept {
  constexpr std::uint16_t kRemote = 0x0200;
  constexpr std::uint16_t kVoltage = 0x0010;
  switch (s) {
    case Cia402State::kNotReadyToSwitchOn:
      return 0x0000;
    case Cia402State::kSwitchOnDisabled:
      return kRemote | 0x0040;
    case Cia402State::kReadyToSwitchOn:
      return kRemote | kVoltage | 0x0021;
    case Cia402State::kSwitchedOn:
      return kRemote | kVoltage | 0x0023;
    case Cia402State::kOperationEnabled:
      return kRemote | kVoltage | 0x0027;
    case Cia402State::kQuickStopActive:
      return kRemote | kVoltage | 0x0007;
    case Cia402State::kFaultReactionActive:
      return kRemote | 0x000F;
    case Cia402State::kFault:
      return kRemote | 0x0008;
  }
  return 0x0008;
}

std::string_view cia402StateName(Cia402State s) noexcept {
  switch (s) {
    case Cia402State::kNotReadyToSwitchOn:
      return "not ready to switch on";
    case Cia402State::kSwitchOnDisabled:
      return "switch on disabled";
    case Cia402State::kReadyToSwitchOn:
      return "ready to switch on";
    case Cia402State::kSwitchedOn:
      return "switched on";
    case Cia402State::kOperationEnabled:
      return "operation enabled";
    case Cia402State::kQuickStopActive:
      return "quick stop active";
    case Cia402State::kFaultReactionActive:
      return "fault reaction active";
    case Cia402State::kFault:
      return "fault";
  }
  return "unknown";
}

core::DriveState driveStateOf(Cia402State s) noexcept {
  switch (s) {
    case Cia402State::kOperationEnabled:
      return core::DriveState::kEnabled;
    case Cia402State::kQuickStopActive:
      return core::DriveState::kQuickStop;
    case Cia402State::kFaultReactionActive:
    case Cia402State::kFault:
      return core::DriveState::kFault;
    default:
      return core::DriveState::kDisabled;
  }
}

std::uint16_t Cia402Master::controlword(bool enable, Cia402State s) noexcept {
  if (s == Cia402State::kFault || s == Cia402State::kFaultReactionActive) {
    if (enable || s == Cia402State::kFaultReactionActive) {
      reset_high_ = false;
      return kCwDisableVoltage;
    }
    reset_high_ = !reset_high_;
    return reset_high_ ? kCwFaultReset : kCwDisableVoltage;
  }
  reset_high_ = false;
  if (s == Cia402State::kQuickStopActive) return kCwDisableVoltage;
  if (!enable) return kCwShutdown;
  switch (s) {
    case Cia402State::kSwitchOnDisabled:
      return kCwShutdown;
    case Cia402State::kReadyToSwitchOn:
      return kCwSwitchOn;
    case Cia402State::kSwitchedOn:
    case Cia402State::kOperationEnabled:
      return kCwEnableOperation;
    default:
      return kCwShutdown;
  }
}

void Cia402Drive::applyControlword(std::uint16_t cw) noexcept {
  const bool reset_edge = (cw & 0x0080) != 0 && (last_cw_ & 0x0080) == 0;
  last_cw_ = cw;
  if (state_ == Cia402State::kFault || state_ == Cia402State::kFaultReactionActive) {
    if (reset_edge) state_ = Cia402State::kSwitchOnDisabled;  // transition 15
    return;
  }
  if (state_ == Cia402State::kNotReadyToSwitchOn) return;
  const bool ev = (cw & 0x0002) != 0;  // enable voltage
  const bool qs = (cw & 0x0004) != 0;  // quick stop (active low)
  const bool so = (cw & 0x0001) != 0;  // switch on
  const bool eo = (cw & 0x0008) != 0;  // enable operation
  if (!ev) {                           // disable voltage: transitions 7, 9, 10, 12
    state_ = Cia402State::kSwitchOnDisabled;
    return;
  }
  if (!qs) {  // quick stop: from operation enabled into quick stop (11), else to switch on disabled
    state_ = state_ == Cia402State::kOperationEnabled || state_ == Cia402State::kQuickStopActive
                 ? Cia402State::kQuickStopActive
                 : Cia402State::kSwitchOnDisabled;
    return;
  }
  if (state_ == Cia402State::kQuickStopActive) return;  // left only by disable voltage here
  if (!so) {                                            // shutdown: 2, 6, 8
    state_ = Cia402State::kReadyToSwitchOn;
    return;
  }
  switch (state_) {
    case Cia402State::kSwitchOnDisabled:
      return;  // needs shutdown first
    case Cia402State::kReadyToSwitchOn:
      state_ = Cia402State::kSwitchedOn;
      break;  // 3
    case Cia402State::kSwitchedOn:
      if (eo) state_ = Cia402State::kOperationEnabled;
      break;  // 4
    case Cia402State::kOperationEnabled:
      if (!eo) state_ = Cia402State::kSwitchedOn;
      break;  // 5
    default:
      break;
  }
}

}  // namespace hybridarm::device::can
