#include "device/can/canopen/canopen_codec.h"

#include <array>

namespace hybridarm::device::can {
namespace {

template <typename Code>
struct CodeText {
  Code code;
  std::string_view text;
};

template <typename Code, std::size_t N>
const std::string_view* findText(const std::array<CodeText<Code>, N>& table, Code code) noexcept {
  for (const auto& e : table) {
    if (e.code == code) return &e.text;
  }
  return nullptr;
}

constexpr std::array<CodeText<std::uint16_t>, 19> kEmcyTexts{{
    {0x0000, "no error (error reset)"},
    {0x2310, "overcurrent: the motor current exceeded the drive's limit"},
    {0x2320, "power stage protection: short circuit in the motor wiring or power stage"},
    {0x3210, "overvoltage: the supply voltage of the power stage is too high"},
    {0x3220, "undervoltage: the supply voltage of the power stage is too low"},
    {0x4210, "overtemperature: the drive's power stage is too hot"},
    {0x4380, "motor thermal overload: the motor's I2t limit was reached"},
    {0x5113, "logic supply voltage too low"},
    {0x7320, "position sensor (encoder) error"},
    {0x7380, "position sensor breach: encoder signals missing or wired wrongly"},
    {0x7390, "hall sensor error"},
    {0x8110, "CAN overrun: received frames were lost"},
    {0x8120, "CAN error passive: the drive sees many bus errors"},
    {0x8130, "CAN heartbeat or life guarding error: the drive lost the master"},
    {0x81FD, "CAN bus-off at the drive"},
    {0x8210, "PDO not processed because of a length error"},
    {0x8250, "RPDO timeout: the drive received no command in time (its own watchdog)"},
    {0x8611, "following error: the motor does not follow the command"},
    {0x6320, "software parameter error: the drive's configuration is inconsistent"},
}};

constexpr std::array<CodeText<std::uint8_t>, 30> kEmcyClassTexts{{
    {0x10, "generic error"},
    {0x20, "current error"},
    {0x21, "current error"},
    {0x22, "current error"},
    {0x23, "current error"},
    {0x30, "voltage error"},
    {0x31, "voltage error"},
    {0x32, "voltage error"},
    {0x33, "voltage error"},
    {0x40, "temperature error"},
    {0x41, "temperature error"},
    {0x42, "temperature error"},
    {0x43, "temperature error"},
    {0x50, "device hardware error"},
    {0x51, "device hardware error"},
    {0x60, "device software error"},
    {0x61, "device software error"},
    {0x62, "device software error"},
    {0x63, "device software error"},
    {0x70, "additional modules (sensor) error"},
    {0x71, "additional modules (sensor) error"},
    {0x72, "additional modules (sensor) error"},
    {0x73, "additional modules (sensor) error"},
    {0x80, "communication error"},
    {0x81, "communication error"},
    {0x82, "communication error"},
    {0x86, "protocol error of the drive (motion)"},
    {0x90, "external error"},
    {0xF0, "additional functions error"},
    {0xFF, "device-specific error"},
}};

constexpr std::array<CodeText<std::uint32_t>, 31> kSdoAbortTexts{{
    {0x05030000, "toggle bit not alternated"},
    {0x05040000, "SDO protocol timed out"},
    {0x05040001, "client/server command specifier not valid or unknown"},
    {0x05040002, "invalid block size"},
    {0x05040003, "invalid sequence number"},
    {0x05040004, "CRC error"},
    {0x05040005, "out of memory"},
    {0x06010000, "unsupported access to an object"},
    {0x06010001, "attempt to read a write-only object"},
    {0x06010002, "attempt to write a read-only object"},
    {0x06020000, "object does not exist in the object dictionary"},
    {0x06040041, "object cannot be mapped to the PDO"},
    {0x06040042, "the number and length of the objects to be mapped would exceed the PDO length"},
    {0x06040043, "general parameter incompatibility"},
    {0x06040047, "general internal incompatibility in the device"},
    {0x06060000, "access failed because of a hardware error"},
    {0x06070010, "data type does not match, length of service parameter does not match"},
    {0x06070012, "data type does not match, length of service parameter too high"},
    {0x06070013, "data type does not match, length of service parameter too low"},
    {0x06090011, "sub-index does not exist"},
    {0x06090030, "invalid value for parameter (download only)"},
    {0x06090031, "value of parameter written too high"},
    {0x06090032, "value of parameter written too low"},
    {0x06090036, "maximum value is less than minimum value"},
    {0x060A0023, "resource not available: SDO connection"},
    {0x08000000, "general error"},
    {0x08000020, "data cannot be transferred or stored to the application"},
    {0x08000021, "data cannot be transferred or stored because of local control"},
    {0x08000022, "data cannot be transferred or stored because of the present device state"},
    {0x08000023, "object dictionary dynamic generation failed or no object dictionary is present"},
    {0x08000024, "no data available"},
}};

[[nodiscard]] bool plainFrame(const CanFrame& f) noexcept {
  return (f.flags & (CanFrame::kError | CanFrame::kRemote | CanFrame::kExtended)) == 0;
}

CanFrame frameOf(std::uint32_t id, std::uint8_t dlc) noexcept {
  CanFrame f;
  f.id = id;
  f.dlc = dlc;
  return f;
}

void putU16(std::uint8_t* p, std::uint16_t v) noexcept {
  p[0] = static_cast<std::uint8_t>(v & 0xFF);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
void putU32(std::uint8_t* p, std::uint32_t v) noexcept {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>((v >> (8 * i)) & 0xFF);
}
[[nodiscard]] std::uint16_t getU16(const std::uint8_t* p) noexcept {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
[[nodiscard]] std::uint32_t getU32(const std::uint8_t* p) noexcept {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

// Command specifiers (CiA 301 7.2.4.3): client ccs / server scs in bits 7..5 of byte 0.
constexpr std::uint8_t kCcsDownloadSegment = 0;
constexpr std::uint8_t kCcsInitiateDownload = 1;
constexpr std::uint8_t kCcsInitiateUpload = 2;
constexpr std::uint8_t kCcsUploadSegment = 3;
constexpr std::uint8_t kScsUploadSegment = 0;
constexpr std::uint8_t kScsDownloadSegment = 1;
constexpr std::uint8_t kScsInitiateUpload = 2;
constexpr std::uint8_t kScsInitiateDownload = 3;
constexpr std::uint8_t kCsAbort = 4;

void encodeIndex(CanFrame& f, const SdoMessage& m) noexcept {
  putU16(&f.data[1], m.index);
  f.data[3] = m.subindex;
}

void decodeIndex(const CanFrame& f, SdoMessage& m) noexcept {
  m.index = getU16(&f.data[1]);
  m.subindex = f.data[3];
}

/// Initiate frame with data or size: layout shared by download request and upload response.
void encodeInitiateWithData(CanFrame& f, std::uint8_t cs, const SdoMessage& m) noexcept {
  std::uint8_t b0 = static_cast<std::uint8_t>(cs << 5);
  encodeIndex(f, m);
  if (m.expedited) {
    const std::uint8_t len = m.length > 4 ? 4 : m.length;
    b0 |= 0x02;
    if (m.size_indicated) b0 |= static_cast<std::uint8_t>(0x01 | ((4 - len) << 2));
    for (std::uint8_t i = 0; i < len; ++i) f.data[4 + i] = m.data[i];
  } else if (m.size_indicated) {
    b0 |= 0x01;
    putU32(&f.data[4], m.size);
  }
  f.data[0] = b0;
}

void decodeInitiateWithData(const CanFrame& f, SdoMessage& m) noexcept {
  const std::uint8_t b0 = f.data[0];
  decodeIndex(f, m);
  m.expedited = (b0 & 0x02) != 0;
  m.size_indicated = (b0 & 0x01) != 0;
  if (m.expedited) {
    m.length = m.size_indicated ? static_cast<std::uint8_t>(4 - ((b0 >> 2) & 0x03)) : 4;
    for (std::uint8_t i = 0; i < 4; ++i) m.data[i] = f.data[4 + i];
  } else if (m.size_indicated) {
    m.size = getU32(&f.data[4]);
  }
}

void encodeSegment(CanFrame& f, std::uint8_t cs, const SdoMessage& m) noexcept {
  const std::uint8_t len = m.length > 7 ? 7 : m.length;
  f.data[0] = static_cast<std::uint8_t>((cs << 5) | (m.toggle ? 0x10 : 0) | ((7 - len) << 1) |
                                        (m.last ? 0x01 : 0));
  for (std::uint8_t i = 0; i < len; ++i) f.data[1 + i] = m.data[i];
}

void decodeSegment(const CanFrame& f, SdoMessage& m) noexcept {
  const std::uint8_t b0 = f.data[0];
  m.toggle = (b0 & 0x10) != 0;
  m.length = static_cast<std::uint8_t>(7 - ((b0 >> 1) & 0x07));
  m.last = (b0 & 0x01) != 0;
  for (std::uint8_t i = 0; i < 7; ++i) m.data[i] = f.data[1 + i];
}

void encodeAbort(CanFrame& f, const SdoMessage& m) noexcept {
  f.data[0] = kCsAbort << 5;
  encodeIndex(f, m);
  putU32(&f.data[4], m.abort_code);
}

void decodeAbort(const CanFrame& f, SdoMessage& m) noexcept {
  m.command = SdoCommand::kAbort;
  decodeIndex(f, m);
  m.abort_code = getU32(&f.data[4]);
}

[[nodiscard]] bool sdoFrame(const CanFrame& f, std::uint32_t base) noexcept {
  return plainFrame(f) && f.dlc == 8 && f.id > base && f.id <= base + 0x7F;
}

}  // namespace

CanFrame encodeNmt(NmtCommand command, std::uint8_t node_id) noexcept {
  CanFrame f = frameOf(kNmtCobId, 2);
  f.data[0] = static_cast<std::uint8_t>(command);
  f.data[1] = node_id;
  return f;
}

std::optional<NmtRequest> decodeNmt(const CanFrame& f) noexcept {
  if (!plainFrame(f) || f.id != kNmtCobId || f.dlc != 2 || f.data[1] > 127) return std::nullopt;
  switch (f.data[0]) {
    case 0x01:
    case 0x02:
    case 0x80:
    case 0x81:
    case 0x82:
      return NmtRequest{static_cast<NmtCommand>(f.data[0]), f.data[1]};
    default:
      return std::nullopt;
  }
}

std::string_view nmtCommandName(NmtCommand command) noexcept {
  switch (command) {
    case NmtCommand::kStart:
      return "start remote node";
    case NmtCommand::kStop:
      return "stop remote node";
    case NmtCommand::kPreOperational:
      return "enter pre-operational";
    case NmtCommand::kResetNode:
      return "reset node";
    case NmtCommand::kResetCommunication:
      return "reset communication";
  }
  return "unknown NMT command";
}

CanFrame encodeSync(std::uint32_t cob_id, std::uint8_t counter) noexcept {
  CanFrame f = frameOf(cob_id, counter == 0 ? 0 : 1);
  f.data[0] = counter;
  return f;
}

bool isSync(const CanFrame& f, std::uint32_t cob_id) noexcept {
  return plainFrame(f) && f.id == cob_id && f.dlc <= 1;
}

CanFrame encodeHeartbeat(std::uint8_t node_id, NmtState state) noexcept {
  CanFrame f = frameOf(kHeartbeatBase + node_id, 1);
  f.data[0] = static_cast<std::uint8_t>(state);
  return f;
}

std::optional<Heartbeat> decodeHeartbeat(const CanFrame& f) noexcept {
  if (!plainFrame(f) || f.id <= kHeartbeatBase || f.id > kHeartbeatBase + 0x7F || f.dlc != 1) {
    return std::nullopt;
  }
  // Bit 7 is the toggle of node guarding (CiA 301 7.2.8.3.2.1); a heartbeat carries it as 0.
  const std::uint8_t s = f.data[0];
  if (s != 0x00 && s != 0x04 && s != 0x05 && s != 0x7F) return std::nullopt;
  return Heartbeat{static_cast<std::uint8_t>(f.id - kHeartbeatBase), static_cast<NmtState>(s)};
}

std::string_view nmtStateName(NmtState state) noexcept {
  switch (state) {
    case NmtState::kBootUp:
      return "boot-up";
    case NmtState::kStopped:
      return "stopped";
    case NmtState::kOperational:
      return "operational";
    case NmtState::kPreOperational:
      return "pre-operational";
  }
  return "unknown";
}

CanFrame encodeEmcy(const Emcy& e) noexcept {
  CanFrame f = frameOf(kEmcyBase + e.node_id, 8);
  putU16(&f.data[0], e.error_code);
  f.data[2] = e.error_register;
  for (std::size_t i = 0; i < 5; ++i) f.data[3 + i] = e.vendor[i];
  return f;
}

std::optional<Emcy> decodeEmcy(const CanFrame& f) noexcept {
  // 0x080 itself is SYNC; EMCY is 0x081..0x0FF with 8 bytes (CiA 301 7.2.7.3.1).
  if (!plainFrame(f) || f.id <= kEmcyBase || f.id > kEmcyBase + 0x7F || f.dlc != 8)
    return std::nullopt;
  Emcy e;
  e.node_id = static_cast<std::uint8_t>(f.id - kEmcyBase);
  e.error_code = getU16(&f.data[0]);
  e.error_register = f.data[2];
  for (std::size_t i = 0; i < 5; ++i) e.vendor[i] = f.data[3 + i];
  return e;
}

std::string_view emcyText(std::uint16_t code) noexcept {
  // EPOS4 Firmware Specification, "Error code definition" (the common ones), then the error class
  // of CiA 301 Table 21.
  if (const auto* exact = findText(kEmcyTexts, code)) return *exact;
  if (const auto* cls = findText(kEmcyClassTexts, static_cast<std::uint8_t>(code >> 8)))
    return *cls;
  return "unknown error code";
}

std::string_view errorRegisterText(std::uint8_t r) noexcept {
  // CiA 301 7.5.2.2, object 0x1001: bit 0 generic .. bit 7 manufacturer-specific.
  if (r & 0x80) return "manufacturer-specific error";
  if (r & 0x20) return "device profile specific error";
  if (r & 0x10) return "communication error";
  if (r & 0x08) return "temperature error";
  if (r & 0x04) return "voltage error";
  if (r & 0x02) return "current error";
  if (r & 0x01) return "generic error";
  return "";
}

CanFrame encodeSdoRequest(std::uint8_t node_id, const SdoMessage& m) noexcept {
  CanFrame f = frameOf(kSdoRxBase + node_id, 8);
  switch (m.command) {
    case SdoCommand::kInitiateDownload:
      encodeInitiateWithData(f, kCcsInitiateDownload, m);
      break;
    case SdoCommand::kDownloadSegment:
      encodeSegment(f, kCcsDownloadSegment, m);
      break;
    case SdoCommand::kInitiateUpload:
      f.data[0] = kCcsInitiateUpload << 5;
      encodeIndex(f, m);
      break;
    case SdoCommand::kUploadSegment:
      f.data[0] = static_cast<std::uint8_t>((kCcsUploadSegment << 5) | (m.toggle ? 0x10 : 0));
      break;
    case SdoCommand::kAbort:
      encodeAbort(f, m);
      break;
  }
  return f;
}

CanFrame encodeSdoResponse(std::uint8_t node_id, const SdoMessage& m) noexcept {
  CanFrame f = frameOf(kSdoTxBase + node_id, 8);
  switch (m.command) {
    case SdoCommand::kInitiateDownload:
      f.data[0] = kScsInitiateDownload << 5;
      encodeIndex(f, m);
      break;
    case SdoCommand::kDownloadSegment:
      f.data[0] = static_cast<std::uint8_t>((kScsDownloadSegment << 5) | (m.toggle ? 0x10 : 0));
      break;
    case SdoCommand::kInitiateUpload:
      encodeInitiateWithData(f, kScsInitiateUpload, m);
      break;
    case SdoCommand::kUploadSegment:
      encodeSegment(f, kScsUploadSegment, m);
      break;
    case SdoCommand::kAbort:
      encodeAbort(f, m);
      break;
  }
  return f;
}

std::optional<SdoMessage> decodeSdoRequest(const CanFrame& f) noexcept {
  if (!sdoFrame(f, kSdoRxBase)) return std::nullopt;
  SdoMessage m;
  switch (f.data[0] >> 5) {
    case kCcsInitiateDownload:
      m.command = SdoCommand::kInitiateDownload;
      decodeInitiateWithData(f, m);
      return m;
    case kCcsDownloadSegment:
      m.command = SdoCommand::kDownloadSegment;
      decodeSegment(f, m);
      return m;
    case kCcsInitiateUpload:
      m.command = SdoCommand::kInitiateUpload;
      decodeIndex(f, m);
      return m;
    case kCcsUploadSegment:
      m.command = SdoCommand::kUploadSegment;
      m.toggle = (f.data[0] & 0x10) != 0;
      return m;
    case kCsAbort:
      decodeAbort(f, m);
      return m;
    default:
      return std::nullopt;
  }
}

std::optional<SdoMessage> decodeSdoResponse(const CanFrame& f) noexcept {
  if (!sdoFrame(f, kSdoTxBase)) return std::nullopt;
  SdoMessage m;
  switch (f.data[0] >> 5) {
    case kScsInitiateDownload:
      m.command = SdoCommand::kInitiateDownload;
      decodeIndex(f, m);
      return m;
    case kScsDownloadSegment:
      m.command = SdoCommand::kDownloadSegment;
      m.toggle = (f.data[0] & 0x10) != 0;
      return m;
    case kScsInitiateUpload:
      m.command = SdoCommand::kInitiateUpload;
      decodeInitiateWithData(f, m);
      return m;
    case kScsUploadSegment:
      m.command = SdoCommand::kUploadSegment;
      decodeSegment(f, m);
      return m;
    case kCsAbort:
      decodeAbort(f, m);
      return m;
    default:
      return std::nullopt;
  }
}

std::string_view sdoAbortText(std::uint32_t code) noexcept {
  // CiA 301 Table 22 (SDO abort codes), in our words.
  if (const auto* text = findText(kSdoAbortTexts, code)) return *text;
  return "unknown abort code";
}

}  // namespace hybridarm::device::can
