#pragma once
/// The candump log format (can-utils `candump -l` / `-L`), one frame a line:
///   (1700000000.123456) can0 123#DEADBEEF
/// time in seconds since the epoch with exactly 6 decimals; the interface; the identifier as 3 hex
/// digits (11-bit) or 8 (29-bit; an error frame is 8 digits with CAN_ERR_FLAG 0x20000000 set, as
/// candump prints it); `#`; the data as 0..8 hex byte pairs, or `R` (remote frame) with an
/// optional DLC digit. CAN FD (`##`) is not part of this format's subset here.
/// Writing and parsing are strict inverses: parse(format(x)) == x for every classic frame.
/// Thread: free functions, reentrant. formatCandumpLine(char*) neither allocates nor throws.

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "device/can/transport/can_channel.h"

namespace hybridarm::device::can {

/// A line's frame with its time (frame.timestamp_ns: ns since the epoch) and its interface.
struct CandumpRecord {
  CanFrame frame;
  std::string interface;
};

/// Longest line formatCandumpLine() writes, terminating NUL included: "(" + 20 digits + "." + 6 +
/// ") " + 15 (IFNAMSIZ - 1) + " " + 8 + "#" + 16 + NUL.
inline constexpr std::size_t kCandumpLineMax = 72;

/// Writes the line for `frame` (without a newline) into `out` and returns its length; 0 when
/// `frame` cannot be written (dlc > 8, identifier out of range, interface empty, longer than 15
/// characters or containing blanks, negative time). Never allocates.
std::size_t formatCandumpLine(const CanFrame& frame, std::string_view interface,
                              std::span<char, kCandumpLineMax> out) noexcept;
/// As above, as a string; throws std::invalid_argument naming what cannot be written.
[[nodiscard]] std::string formatCandumpLine(const CanFrame& frame, std::string_view interface);

struct CandumpLineResult {
  std::optional<CandumpRecord> record;
  std::string error;  ///< what is wrong, without the line number; empty on success
};
/// Parses one line (no newline). Strict: any deviation from the format is an error.
[[nodiscard]] CandumpLineResult parseCandumpLine(std::string_view line);

struct CandumpLogResult {
  std::vector<CandumpRecord> records;
  std::string error;  ///< "line N: ..." for the first malformed line; empty on success
  [[nodiscard]] bool ok() const noexcept { return error.empty(); }
};
/// Parses a whole log. Empty lines are skipped (a log ends with a newline); a "\r\n" line end is
/// accepted. Stops at the first malformed line, giving its 1-based number.
[[nodiscard]] CandumpLogResult parseCandumpLog(std::string_view text);

/// Feeds `records` to `sink` in order; returns how many were fed.
std::size_t replay(std::span<const CandumpRecord> records,
                   const std::function<void(const CandumpRecord&)>& sink);
/// Parses `text` and replays it; nothing is fed when the log has a malformed line. Returns the
/// parse error (empty on success).
std::string replayCandumpLog(std::string_view text,
                             const std::function<void(const CandumpRecord&)>& sink);

}  // namespace hybridarm::device::can
