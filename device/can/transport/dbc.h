#pragma once
/// A parser for the subset of the Vector DBC format that resources/can/hybridarm.dbc uses, and a
/// decoder of frames into physical signal values:
///   VERSION "<text>"
///   NS_ : (indented names) / BS_: (skipped)
///   BU_: <node> ...
///   BO_ <id> <name>: <dlc> <transmitter>          id bit 31 set: 29-bit identifier
///    SG_ <name> : <start>|<length>@<1 intel | 0 motorola><+ unsigned | - signed>
///        (<factor>,<offset>) [<min>|<max>] "<unit>" <receiver>[,<receiver>...]
///   CM_ [BU_ <node> | BO_ <id> | SG_ <id> <signal>] "<text>";
///   VAL_ <id> <signal> <value> "<text>" ... ;
/// Attribute and other statements (BA_DEF_, BA_, VAL_TABLE_, BO_TX_BU_, ...) are recognised and
/// skipped; multiplexed signals, float signals (SIG_VALTYPE_), CAN FD (dlc > 8) and unknown
/// keywords are errors.
/// Physical value = raw * factor + offset (the DBC definition). Bit numbering (Vector): intel
/// start = least significant bit, counting bit 0 = LSB of byte 0; motorola start = most significant
/// bit, in the same per-byte numbering, continuing into the next byte's MSB.
/// Thread: immutable after parsing; decoding is reentrant. Parsing and decoding allocate.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "device/can/transport/can_channel.h"
#include "device/can/transport/candump_log.h"

namespace hybridarm::device::can {

struct DbcValueName {
  std::int64_t value = 0;
  std::string name;
};

struct DbcSignal {
  std::string name;
  std::uint32_t start_bit = 0;
  std::uint32_t length = 1;   ///< bits, 1..64
  bool little_endian = true;  ///< @1 intel; @0 motorola
  bool is_signed = false;     ///< '-': two's complement
  double factor = 1.0;
  double offset = 0.0;
  double minimum = 0.0;
  double maximum = 0.0;
  std::string unit;
  std::vector<std::string> receivers;
  std::string comment;
  std::vector<DbcValueName> value_names;  ///< VAL_
  std::size_t line = 0;                   ///< where it is defined
};

struct DbcMessage {
  std::uint32_t id = 0;  ///< without the extended bit
  bool extended = false;
  std::string name;
  std::uint8_t dlc = 0;
  std::string transmitter;
  std::string comment;
  std::vector<DbcSignal> signals;
  std::size_t line = 0;

  [[nodiscard]] const DbcSignal* signal(std::string_view signal_name) const noexcept;
};

struct Dbc {
  std::string version;
  std::vector<std::string> nodes;
  std::vector<DbcMessage> messages;

  [[nodiscard]] const DbcMessage* message(std::uint32_t id, bool extended) const noexcept;
  [[nodiscard]] const DbcMessage* message(std::string_view name) const noexcept;
};

struct DbcParseResult {
  std::optional<Dbc> dbc;
  std::string error;  ///< "line N: ..." ; empty on success
  explicit operator bool() const noexcept { return dbc.has_value(); }
};
[[nodiscard]] DbcParseResult parseDbc(std::string_view text);

struct DecodedSignal {
  std::string name;
  std::uint64_t raw = 0;   ///< the bits as read
  std::int64_t value = 0;  ///< raw, sign-extended for signed signals
  double physical = 0.0;   ///< value * factor + offset
  std::string unit;
  std::string value_name;  ///< VAL_ text for `value`, if any
  bool in_range = true;    ///< within [min, max] (when max > min)
};

struct DecodedMessage {
  const DbcMessage* message = nullptr;
  std::vector<DecodedSignal> signals;
  std::string error;  ///< e.g. the frame is shorter than the message; signals then empty
};

/// nullopt when no message of `dbc` has the frame's identifier (or the frame is an error frame).
[[nodiscard]] std::optional<DecodedMessage> decodeFrame(const Dbc& dbc, const CanFrame& frame);
/// True when every bit of `signal` lies below bit `bits` (a message of bits / 8 bytes).
[[nodiscard]] bool signalFits(const DbcSignal& signal, std::uint32_t bits) noexcept;
/// The raw bits of `signal` in `data` (8 bytes; the caller checked it fits the message).
[[nodiscard]] std::uint64_t extractSignalBits(const DbcSignal& signal,
                                              const std::uint8_t* data) noexcept;

struct DecodedRecord {
  CandumpRecord record;
  std::string message_name;  ///< empty when the identifier is not in the DBC
  std::vector<DecodedSignal> signals;
  std::string note;  ///< error frame description, or why decoding failed
};
struct DecodedLog {
  std::vector<DecodedRecord> records;
  std::string error;  ///< the candump or DBC parse error; empty on success
  [[nodiscard]] bool ok() const noexcept { return error.empty(); }
};
/// Parses a candump log and decodes each frame with `dbc`. Error frames get their description
/// (can_error.h) in `note`.
[[nodiscard]] DecodedLog decodeCandumpWithDbc(std::string_view log_text, const Dbc& dbc);
/// As above, parsing `dbc_text` first (its errors are prefixed "DBC ").
[[nodiscard]] DecodedLog decodeCandumpWithDbc(std::string_view log_text, std::string_view dbc_text);

}  // namespace hybridarm::device::can
