#include "device/can/transport/can_error.h"

#include <linux/can.h>
#include <linux/can/error.h>

#include <array>
#include <cstdio>

namespace hybridarm::device::can {
namespace {

// Most severe first: the first one present becomes CanBusError::kind.
constexpr std::array kBySeverity = {
    CanBusErrorKind::kBusOff,
    CanBusErrorKind::kErrorPassive,
    CanBusErrorKind::kNoAck,
    CanBusErrorKind::kTransceiver,
    CanBusErrorKind::kTxTimeout,
    CanBusErrorKind::kRxOverflow,
    CanBusErrorKind::kTxOverflow,
    CanBusErrorKind::kProtocolViolation,
    CanBusErrorKind::kBusError,
    CanBusErrorKind::kErrorWarning,
    CanBusErrorKind::kControllerProblem,
    CanBusErrorKind::kUnspecified,
    CanBusErrorKind::kLostArbitration,
    CanBusErrorKind::kRestarted,
    CanBusErrorKind::kBackToErrorActive,
};
static_assert(kBySeverity.size() == kCanBusErrorKindCount);

constexpr std::uint32_t bit(CanBusErrorKind k) { return 1U << static_cast<unsigned>(k); }

std::string hex2(std::uint8_t v) {
  char buf[8];
  std::snprintf(buf, sizeof(buf), "0x%02X", v);
  return buf;
}

std::string protocolTypeText(std::uint8_t type) {
  if (type == CAN_ERR_PROT_UNSPEC) return "unspecified violation";
  struct Name {
    std::uint8_t bit;
    const char* text;
  };
  static constexpr Name kNames[] = {
      {CAN_ERR_PROT_BIT, "single bit error"},
      {CAN_ERR_PROT_FORM, "frame format error"},
      {CAN_ERR_PROT_STUFF, "bit stuffing error"},
      {CAN_ERR_PROT_BIT0, "could not send a dominant bit"},
      {CAN_ERR_PROT_BIT1, "could not send a recessive bit"},
      {CAN_ERR_PROT_OVERLOAD, "bus overload"},
      {CAN_ERR_PROT_ACTIVE, "active error announcement"},
      {CAN_ERR_PROT_TX, "while transmitting"},
  };
  std::string out;
  for (const Name& n : kNames) {
    if ((type & n.bit) == 0) continue;
    if (!out.empty()) out += ", ";
    out += n.text;
  }
  return out;
}

std::string protocolLocationText(std::uint8_t loc) {
  switch (loc) {
    case CAN_ERR_PROT_LOC_UNSPEC:
      return "unspecified location";
    case CAN_ERR_PROT_LOC_SOF:
      return "start of frame";
    case CAN_ERR_PROT_LOC_ID28_21:
      return "identifier bits 28-21";
    case CAN_ERR_PROT_LOC_ID20_18:
      return "identifier bits 20-18";
    case CAN_ERR_PROT_LOC_SRTR:
      return "substitute RTR bit";
    case CAN_ERR_PROT_LOC_IDE:
      return "identifier extension bit";
    case CAN_ERR_PROT_LOC_ID17_13:
      return "identifier bits 17-13";
    case CAN_ERR_PROT_LOC_ID12_05:
      return "identifier bits 12-5";
    case CAN_ERR_PROT_LOC_ID04_00:
      return "identifier bits 4-0";
    case CAN_ERR_PROT_LOC_RTR:
      return "RTR bit";
    case CAN_ERR_PROT_LOC_RES1:
      return "reserved bit 1";
    case CAN_ERR_PROT_LOC_RES0:
      return "reserved bit 0";
    case CAN_ERR_PROT_LOC_DLC:
      return "data length code";
    case CAN_ERR_PROT_LOC_DATA:
      return "data field";
    case CAN_ERR_PROT_LOC_CRC_SEQ:
      return "CRC sequence";
    case CAN_ERR_PROT_LOC_CRC_DEL:
      return "CRC delimiter";
    case CAN_ERR_PROT_LOC_ACK:
      return "ACK slot";
    case CAN_ERR_PROT_LOC_ACK_DEL:
      return "ACK delimiter";
    case CAN_ERR_PROT_LOC_EOF:
      return "end of frame";
    case CAN_ERR_PROT_LOC_INTERM:
      return "intermission";
    default:
      return "location " + hex2(loc);
  }
}

std::string transceiverText(std::uint8_t status) {
  switch (status) {
    case CAN_ERR_TRX_UNSPEC:
      return "unspecified transceiver fault";
    case CAN_ERR_TRX_CANH_NO_WIRE:
      return "CAN_H not connected";
    case CAN_ERR_TRX_CANH_SHORT_TO_BAT:
      return "CAN_H shorted to the battery";
    case CAN_ERR_TRX_CANH_SHORT_TO_VCC:
      return "CAN_H shorted to VCC";
    case CAN_ERR_TRX_CANH_SHORT_TO_GND:
      return "CAN_H shorted to ground";
    case CAN_ERR_TRX_CANL_NO_WIRE:
      return "CAN_L not connected";
    case CAN_ERR_TRX_CANL_SHORT_TO_BAT:
      return "CAN_L shorted to the battery";
    case CAN_ERR_TRX_CANL_SHORT_TO_VCC:
      return "CAN_L shorted to VCC";
    case CAN_ERR_TRX_CANL_SHORT_TO_GND:
      return "CAN_L shorted to ground";
    case CAN_ERR_TRX_CANL_SHORT_TO_CANH:
      return "CAN_L shorted to CAN_H";
    default:
      return "transceiver status " + hex2(status);
  }
}

std::string directionText(std::uint8_t status, std::uint8_t rx_bit, std::uint8_t tx_bit) {
  const bool rx = (status & rx_bit) != 0;
  const bool tx = (status & tx_bit) != 0;
  if (rx && tx) return "receive and transmit";
  return rx ? "receive" : "transmit";
}

std::string kindText(const CanBusError& e, CanBusErrorKind k) {
  switch (k) {
    case CanBusErrorKind::kUnspecified:
      return "the controller reported an error without saying which";
    case CanBusErrorKind::kTxTimeout:
      return "a transmission timed out in the driver (is the bus connected and terminated?)";
    case CanBusErrorKind::kLostArbitration:
      return "arbitration lost at bit " + std::to_string(e.lost_arbitration_bit) +
             " (another node sent a higher-priority frame; the frame is retried)";
    case CanBusErrorKind::kControllerProblem:
      return "controller problem (status " + hex2(e.controller_status) + ")";
    case CanBusErrorKind::kRxOverflow:
      return "receive overflow: the controller lost received frames";
    case CanBusErrorKind::kTxOverflow:
      return "transmit overflow in the controller";
    case CanBusErrorKind::kErrorWarning:
      return "error warning: the " +
             directionText(e.controller_status, CAN_ERR_CRTL_RX_WARNING, CAN_ERR_CRTL_TX_WARNING) +
             " error counter reached " + std::to_string(CAN_ERROR_WARNING_THRESHOLD) +
             " (the bus is disturbed)";
    case CanBusErrorKind::kErrorPassive:
      return "error passive: the " +
             directionText(e.controller_status, CAN_ERR_CRTL_RX_PASSIVE, CAN_ERR_CRTL_TX_PASSIVE) +
             " error counter reached " + std::to_string(CAN_ERROR_PASSIVE_THRESHOLD) +
             "; the controller may no longer signal errors and is close to bus-off";
    case CanBusErrorKind::kBackToErrorActive:
      return "back to error active: the controller recovered";
    case CanBusErrorKind::kProtocolViolation:
      return "protocol violation: " + protocolTypeText(e.protocol_type) + " at the " +
             protocolLocationText(e.protocol_location);
    case CanBusErrorKind::kTransceiver:
      return "transceiver fault: " + transceiverText(e.transceiver_status);
    case CanBusErrorKind::kNoAck:
      return "no acknowledgement: no other node acknowledged our frame (nodes off or unplugged?)";
    case CanBusErrorKind::kBusOff:
      return "bus-off: the CAN controller has left the bus after too many errors; no frame is "
             "sent or received until it is restarted";
    case CanBusErrorKind::kBusError:
      return "bus error";
    case CanBusErrorKind::kRestarted:
      return "the controller restarted after bus-off";
  }
  return "unknown condition";
}

}  // namespace

CanBusErrorSeverity severityOf(CanBusErrorKind kind) noexcept {
  switch (kind) {
    case CanBusErrorKind::kBusOff:
      return CanBusErrorSeverity::kFatal;
    case CanBusErrorKind::kLostArbitration:
    case CanBusErrorKind::kRestarted:
    case CanBusErrorKind::kBackToErrorActive:
      return CanBusErrorSeverity::kInfo;
    default:
      return CanBusErrorSeverity::kWarning;
  }
}

std::optional<CanBusError> decodeCanError(const CanFrame& frame) noexcept {
  if ((frame.flags & CanFrame::kError) == 0) return std::nullopt;
  CanBusError e;
  e.classes = frame.id & CAN_ERR_MASK;
  // Detail bytes beyond the frame's dlc are not reported: read them as zero.
  auto byte = [&](std::size_t i) -> std::uint8_t { return i < frame.dlc ? frame.data[i] : 0; };
  const std::uint32_t c = e.classes;
  if ((c & CAN_ERR_TX_TIMEOUT) != 0) e.kinds |= bit(CanBusErrorKind::kTxTimeout);
  if ((c & CAN_ERR_LOSTARB) != 0) {
    e.kinds |= bit(CanBusErrorKind::kLostArbitration);
    e.lost_arbitration_bit = byte(0);
  }
  if ((c & CAN_ERR_CRTL) != 0) {
    e.controller_status = byte(1);
    const std::uint8_t s = e.controller_status;
    if ((s & CAN_ERR_CRTL_RX_OVERFLOW) != 0) e.kinds |= bit(CanBusErrorKind::kRxOverflow);
    if ((s & CAN_ERR_CRTL_TX_OVERFLOW) != 0) e.kinds |= bit(CanBusErrorKind::kTxOverflow);
    if ((s & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0) {
      e.kinds |= bit(CanBusErrorKind::kErrorWarning);
    }
    if ((s & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0) {
      e.kinds |= bit(CanBusErrorKind::kErrorPassive);
    }
    if ((s & CAN_ERR_CRTL_ACTIVE) != 0) e.kinds |= bit(CanBusErrorKind::kBackToErrorActive);
    constexpr std::uint8_t kNamed = CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW |
                                    CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING |
                                    CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE |
                                    CAN_ERR_CRTL_ACTIVE;
    if (s == CAN_ERR_CRTL_UNSPEC || (s & ~kNamed) != 0) {
      e.kinds |= bit(CanBusErrorKind::kControllerProblem);
    }
  }
  if ((c & CAN_ERR_PROT) != 0) {
    e.kinds |= bit(CanBusErrorKind::kProtocolViolation);
    e.protocol_type = byte(2);
    e.protocol_location = byte(3);
  }
  if ((c & CAN_ERR_TRX) != 0) {
    e.kinds |= bit(CanBusErrorKind::kTransceiver);
    e.transceiver_status = byte(4);
  }
  if ((c & CAN_ERR_ACK) != 0) e.kinds |= bit(CanBusErrorKind::kNoAck);
  if ((c & CAN_ERR_BUSOFF) != 0) e.kinds |= bit(CanBusErrorKind::kBusOff);
  if ((c & CAN_ERR_BUSERROR) != 0) e.kinds |= bit(CanBusErrorKind::kBusError);
  if ((c & CAN_ERR_RESTARTED) != 0) e.kinds |= bit(CanBusErrorKind::kRestarted);
  if ((c & CAN_ERR_CNT) != 0) {
    e.has_error_counters = true;
    e.tx_error_count = byte(6);
    e.rx_error_count = byte(7);
  }
  if (e.kinds == 0) e.kinds = bit(CanBusErrorKind::kUnspecified);
  for (CanBusErrorKind k : kBySeverity) {
    if (e.has(k)) {
      e.kind = k;
      break;
    }
  }
  e.severity = severityOf(e.kind);
  return e;
}

std::string_view toString(CanBusErrorKind kind) noexcept {
  switch (kind) {
    case CanBusErrorKind::kUnspecified:
      return "unspecified error";
    case CanBusErrorKind::kTxTimeout:
      return "transmit timeout";
    case CanBusErrorKind::kLostArbitration:
      return "lost arbitration";
    case CanBusErrorKind::kControllerProblem:
      return "controller problem";
    case CanBusErrorKind::kRxOverflow:
      return "receive overflow";
    case CanBusErrorKind::kTxOverflow:
      return "transmit overflow";
    case CanBusErrorKind::kErrorWarning:
      return "error warning";
    case CanBusErrorKind::kErrorPassive:
      return "error passive";
    case CanBusErrorKind::kBackToErrorActive:
      return "back to error active";
    case CanBusErrorKind::kProtocolViolation:
      return "protocol violation";
    case CanBusErrorKind::kTransceiver:
      return "transceiver fault";
    case CanBusErrorKind::kNoAck:
      return "no acknowledgement";
    case CanBusErrorKind::kBusOff:
      return "bus-off";
    case CanBusErrorKind::kBusError:
      return "bus error";
    case CanBusErrorKind::kRestarted:
      return "controller restarted";
  }
  return "unknown";
}

std::string_view toString(CanBusErrorSeverity severity) noexcept {
  switch (severity) {
    case CanBusErrorSeverity::kInfo:
      return "info";
    case CanBusErrorSeverity::kWarning:
      return "warning";
    case CanBusErrorSeverity::kFatal:
      return "fatal";
  }
  return "unknown";
}

std::string describe(const CanBusError& error) {
  std::string out;
  for (CanBusErrorKind k : kBySeverity) {
    if (!error.has(k)) continue;
    if (!out.empty()) out += "; ";
    out += kindText(error, k);
  }
  if (error.has_error_counters) {
    out += " (error counters: transmit " + std::to_string(error.tx_error_count) + ", receive " +
           std::to_string(error.rx_error_count) + ")";
  }
  return out;
}

}  // namespace hybridarm::device::can
