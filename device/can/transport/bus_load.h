#pragma once
/// Bus load of classic CAN (ISO 11898-1): bits a frame occupies on the wire, and the fraction of
/// a bitrate that a set of periodic frames uses. The CANopen layer refuses a profile above
/// kBusLoadLimit.
/// Thread: pure functions. canFrameBits() is constexpr and noexcept; busLoad() throws
/// std::invalid_argument naming the bad frame (dlc > 8, negative or non-finite rate) or bitrate.

#include <cstdint>
#include <span>
#include <string>

namespace hybridarm::device::can {

/// The load above which a configuration is refused (issue #7: 80 %).
inline constexpr double kBusLoadLimit = 0.80;

enum class BitStuffing : std::uint8_t {
  kNone,       ///< the frame's nominal bits only (a lower bound)
  kWorstCase,  ///< plus the most stuff bits the frame can need (the dimensioning figure)
};

/// Bits of one classic CAN data or remote frame including the 3-bit interframe space.
///   Stuffed region: SOF 1 + arbitration + control + data 8*n + CRC 15 bits =
///     standard: 1 + 11 (id) + 1 (RTR) + 1 (IDE) + 1 (r0) + 4 (DLC) + 15 = 34 + 8n
///     extended: 1 + 11 + 1 (SRR) + 1 (IDE) + 18 + 1 (RTR) + 2 (r1, r0) + 4 + 15 = 54 + 8n
///   Not stuffed: CRC delimiter 1 + ACK slot 1 + ACK delimiter 1 + EOF 7 + IFS 3 = 13.
///   Worst-case stuff bits: floor((g - 1) / 4) for g stuffed bits: after the first 5 equal bits
///   every 4 further bits can force one (a stuff bit starts the next run), the bound of Davis,
///   Burns, Bril and Lukkien, "Controller Area Network (CAN) schedulability analysis: refuted,
///   revisited and revised", Real-Time Systems 35 (2007), eq. (1).
/// A remote frame carries no data field, whatever its DLC. dlc is clamped to 8.
[[nodiscard]] constexpr std::uint32_t canFrameBits(
    std::uint32_t dlc, bool extended, bool remote = false,
    BitStuffing stuffing = BitStuffing::kWorstCase) noexcept {
  const std::uint32_t data_bytes = remote ? 0 : (dlc > 8 ? 8 : dlc);
  const std::uint32_t g = (extended ? 54U : 34U) + 8U * data_bytes;
  const std::uint32_t stuff = stuffing == BitStuffing::kWorstCase ? (g - 1) / 4 : 0;
  return g + 13U + stuff;
}

/// A frame sent periodically.
struct PeriodicCanFrame {
  std::string name;  ///< for error messages
  std::uint32_t dlc = 8;
  bool extended = false;
  bool remote = false;
  double rate_hz = 0.0;  ///< frames per second
};

/// Σ bits_i × rate_i / bitrate: the fraction of the bus the frames use (1.0 = saturated).
[[nodiscard]] double busLoad(std::span<const PeriodicCanFrame> frames, double bitrate_bps,
                             BitStuffing stuffing = BitStuffing::kWorstCase);

/// "bus load 42.1 % of 1000 kbit/s (limit 80 %)" with the three largest contributors.
[[nodiscard]] std::string describeBusLoad(std::span<const PeriodicCanFrame> frames,
                                          double bitrate_bps,
                                          BitStuffing stuffing = BitStuffing::kWorstCase);

}  // namespace hybridarm::device::can
