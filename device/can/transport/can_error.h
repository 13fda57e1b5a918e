#pragma once
/// Decoding of the error frames a SocketCAN controller reports (CanFrame::kError; the class bits
/// and the data bytes are laid out in <linux/can/error.h>) into a typed CanBusError: which
/// conditions the frame reports, the most severe of them, and the details (controller status,
/// protocol violation type and location, transceiver status, error counters). The CANopen layer
/// turns these into supervisor events; describe() gives the plain-language text for the operator.
/// Thread and real-time safety: decodeCanError() is pure, noexcept, allocation-free; describe()
/// allocates (for logs and the UI, not for the cycle).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "device/can/transport/can_channel.h"

namespace hybridarm::device::can {

/// One condition an error frame can report. Several may come in one frame.
enum class CanBusErrorKind : std::uint8_t {
  kUnspecified,        ///< an error frame with no class bit set
  kTxTimeout,          ///< CAN_ERR_TX_TIMEOUT: the driver timed out a transmission
  kLostArbitration,    ///< CAN_ERR_LOSTARB (data[0]: the bit where it was lost)
  kControllerProblem,  ///< CAN_ERR_CRTL with no subcode, or one we do not name
  kRxOverflow,         ///< CAN_ERR_CRTL_RX_OVERFLOW: frames were lost in the controller
  kTxOverflow,         ///< CAN_ERR_CRTL_TX_OVERFLOW
  kErrorWarning,       ///< CAN_ERR_CRTL_{RX,TX}_WARNING: an error counter reached 96
  kErrorPassive,       ///< CAN_ERR_CRTL_{RX,TX}_PASSIVE: an error counter reached 128
  kBackToErrorActive,  ///< CAN_ERR_CRTL_ACTIVE: recovered from warning/passive
  kProtocolViolation,  ///< CAN_ERR_PROT (data[2] type, data[3] location)
  kTransceiver,        ///< CAN_ERR_TRX (data[4]: wiring fault)
  kNoAck,              ///< CAN_ERR_ACK: nobody acknowledged our frame (no node, or no wire)
  kBusOff,             ///< CAN_ERR_BUSOFF: the controller left the bus (TEC > 255)
  kBusError,           ///< CAN_ERR_BUSERROR
  kRestarted,          ///< CAN_ERR_RESTARTED: the controller restarted after bus-off
};
inline constexpr int kCanBusErrorKindCount = 15;

enum class CanBusErrorSeverity : std::uint8_t {
  kInfo,     ///< a recovery (back to error active, restarted)
  kWarning,  ///< the link still works but is degraded or lost a frame
  kFatal,    ///< the link is gone: bus-off
};

struct CanBusError {
  CanBusErrorKind kind = CanBusErrorKind::kUnspecified;  ///< the most severe condition reported
  CanBusErrorSeverity severity = CanBusErrorSeverity::kWarning;  ///< severity of `kind`
  std::uint32_t kinds = 0;                ///< bit (1 << kind) for every condition in the frame
  std::uint32_t classes = 0;              ///< the raw CAN_ERR_* class bits
  std::uint8_t lost_arbitration_bit = 0;  ///< data[0] (CAN_ERR_LOSTARB)
  std::uint8_t controller_status = 0;     ///< data[1] (CAN_ERR_CRTL_*)
  std::uint8_t protocol_type = 0;         ///< data[2] (CAN_ERR_PROT_*)
  std::uint8_t protocol_location = 0;     ///< data[3] (CAN_ERR_PROT_LOC_*)
  std::uint8_t transceiver_status = 0;    ///< data[4] (CAN_ERR_TRX_*)
  bool has_error_counters = false;        ///< CAN_ERR_CNT: data[6], data[7] valid
  std::uint8_t tx_error_count = 0;
  std::uint8_t rx_error_count = 0;

  [[nodiscard]] bool has(CanBusErrorKind k) const noexcept {
    return (kinds & (1U << static_cast<unsigned>(k))) != 0;
  }
  /// True when the link cannot carry frames any more (bus-off).
  [[nodiscard]] bool fatal() const noexcept { return severity == CanBusErrorSeverity::kFatal; }
};

/// nullopt when `frame` is not an error frame (kError not set).
[[nodiscard]] std::optional<CanBusError> decodeCanError(const CanFrame& frame) noexcept;

[[nodiscard]] CanBusErrorSeverity severityOf(CanBusErrorKind kind) noexcept;
/// Short name, e.g. "bus-off".
[[nodiscard]] std::string_view toString(CanBusErrorKind kind) noexcept;
[[nodiscard]] std::string_view toString(CanBusErrorSeverity severity) noexcept;
/// Plain language, every condition of the frame, most severe first, with its details, e.g.
/// "bus-off: the CAN controller has left the bus after too many errors; ...".
[[nodiscard]] std::string describe(const CanBusError& error);

}  // namespace hybridarm::device::can
