#pragma once
/// CANopen (CiA 301) frame codecs as pure functions: NMT (7.2.8.3.1), SYNC (7.2.5), heartbeat
/// (7.2.8.3.2.2), EMCY (7.2.7) and SDO (7.2.4.3), and the texts of SDO abort codes (7.2.4.3.17),
/// of the error register (0x1001) and of the EMCY error codes a CiA 402 drive and the EPOS4 send.
/// Thread and real-time safety: every function is noexcept, allocates nothing, keeps no state.
/// Decoders return std::nullopt for a frame that is not of their kind or malformed (wrong DLC,
/// unknown command specifier, remote or error frame).

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

#include "device/can/transport/can_channel.h"

namespace hybridarm::device::can {

// CiA 301 predefined connection set: function code bases (7.3.5, Table 73).
inline constexpr std::uint32_t kNmtCobId = 0x000;
inline constexpr std::uint32_t kEmcyBase = 0x080;
inline constexpr std::uint32_t kSdoTxBase = 0x580;  ///< server -> client (responses)
inline constexpr std::uint32_t kSdoRxBase = 0x600;  ///< client -> server (requests)
inline constexpr std::uint32_t kHeartbeatBase = 0x700;

enum class NmtCommand : std::uint8_t {
  kStart = 0x01,
  kStop = 0x02,
  kPreOperational = 0x80,
  kResetNode = 0x81,
  kResetCommunication = 0x82,
};

/// The NMT state a node reports in its heartbeat (CiA 301 7.2.8.3.2.2, Table 57).
enum class NmtState : std::uint8_t {
  kBootUp = 0x00,
  kStopped = 0x04,
  kOperational = 0x05,
  kPreOperational = 0x7F,
};

struct NmtRequest {
  NmtCommand command = NmtCommand::kStart;
  std::uint8_t node_id = 0;  ///< 0: all nodes
};

struct Heartbeat {
  std::uint8_t node_id = 0;
  NmtState state = NmtState::kBootUp;
};

struct Emcy {
  std::uint8_t node_id = 0;
  std::uint16_t error_code = 0;     ///< CiA 301 Table 21 / CiA 402 / EPOS4; 0x0000: error reset
  std::uint8_t error_register = 0;  ///< 0x1001
  std::array<std::uint8_t, 5> vendor{};
};

[[nodiscard]] CanFrame encodeNmt(NmtCommand command, std::uint8_t node_id) noexcept;
[[nodiscard]] std::optional<NmtRequest> decodeNmt(const CanFrame& frame) noexcept;
[[nodiscard]] std::string_view nmtCommandName(NmtCommand command) noexcept;

/// SYNC without counter (DLC 0) when counter is 0, else with the CiA 301 counter byte (1..240).
[[nodiscard]] CanFrame encodeSync(std::uint32_t cob_id, std::uint8_t counter) noexcept;
/// True for a SYNC frame on cob_id (DLC 0 or 1).
[[nodiscard]] bool isSync(const CanFrame& frame, std::uint32_t cob_id) noexcept;

[[nodiscard]] CanFrame encodeHeartbeat(std::uint8_t node_id, NmtState state) noexcept;
[[nodiscard]] std::optional<Heartbeat> decodeHeartbeat(const CanFrame& frame) noexcept;
[[nodiscard]] std::string_view nmtStateName(NmtState state) noexcept;

[[nodiscard]] CanFrame encodeEmcy(const Emcy& emcy) noexcept;
[[nodiscard]] std::optional<Emcy> decodeEmcy(const CanFrame& frame) noexcept;
/// A plain-language sentence for an EMCY error code: EPOS4 codes first, then the CiA 301 classes
/// (the high byte). Never empty.
[[nodiscard]] std::string_view emcyText(std::uint16_t error_code) noexcept;
/// The name of the highest set bit of the error register 0x1001 ("" for 0).
[[nodiscard]] std::string_view errorRegisterText(std::uint8_t error_register) noexcept;

// ---- SDO (CiA 301 7.2.4.3) ---------------------------------------------------------------

enum class SdoCommand : std::uint8_t {
  kInitiateDownload,  ///< request: data (expedited) or size; response: confirmation
  kDownloadSegment,
  kInitiateUpload,  ///< request: index; response: data (expedited) or size
  kUploadSegment,
  kAbort,
};

/// One SDO frame, either direction. Which fields matter depends on command and direction.
struct SdoMessage {
  SdoCommand command = SdoCommand::kAbort;
  std::uint16_t index = 0;
  std::uint8_t subindex = 0;
  bool expedited = false;       ///< initiate: data in bytes 4..7
  bool size_indicated = false;  ///< initiate: size or data length given
  bool toggle = false;          ///< segments
  bool last = false;            ///< segments: c bit, no more segments
  std::uint8_t length = 0;      ///< bytes of data valid in `data` (expedited: 0..4, segment: 0..7)
  std::uint32_t size = 0;       ///< initiate, not expedited: total bytes (when size_indicated)
  std::uint32_t abort_code = 0;
  std::array<std::uint8_t, 7> data{};
};

/// Encodes a request (client -> server, on 0x600 + node) or a response (on 0x580 + node).
[[nodiscard]] CanFrame encodeSdoRequest(std::uint8_t node_id, const SdoMessage& m) noexcept;
[[nodiscard]] CanFrame encodeSdoResponse(std::uint8_t node_id, const SdoMessage& m) noexcept;
/// Decodes the 8 bytes of an SDO frame; nullopt for a DLC other than 8 or an unknown specifier.
[[nodiscard]] std::optional<SdoMessage> decodeSdoRequest(const CanFrame& frame) noexcept;
[[nodiscard]] std::optional<SdoMessage> decodeSdoResponse(const CanFrame& frame) noexcept;

// CiA 301 Table 22: SDO abort codes used here.
inline constexpr std::uint32_t kSdoAbortToggle = 0x05030000;
inline constexpr std::uint32_t kSdoAbortTimeout = 0x05040000;
inline constexpr std::uint32_t kSdoAbortCommand = 0x05040001;
inline constexpr std::uint32_t kSdoAbortUnsupportedAccess = 0x06010000;
inline constexpr std::uint32_t kSdoAbortReadOnly = 0x06010002;
inline constexpr std::uint32_t kSdoAbortNoObject = 0x06020000;
inline constexpr std::uint32_t kSdoAbortNotMappable = 0x06040041;
inline constexpr std::uint32_t kSdoAbortPdoLength = 0x06040042;
inline constexpr std::uint32_t kSdoAbortLength = 0x06070010;
inline constexpr std::uint32_t kSdoAbortNoSubindex = 0x06090011;
inline constexpr std::uint32_t kSdoAbortValueRange = 0x06090030;
inline constexpr std::uint32_t kSdoAbortGeneral = 0x08000000;
inline constexpr std::uint32_t kSdoAbortDeviceState = 0x08000022;

/// The CiA 301 text of an abort code, or "unknown abort code" (never empty).
[[nodiscard]] std::string_view sdoAbortText(std::uint32_t abort_code) noexcept;

}  // namespace hybridarm::device::can
