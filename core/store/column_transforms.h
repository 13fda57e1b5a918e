#pragma once
/// The steps of the column codec (sample_codec.h): prediction, the shift, the byte planes, the
/// grid of sensor counts, and the choices between them. Words are 64-bit and all arithmetic on
/// them wraps, so every step is exactly invertible. Internal to core/store; its tests use it.
/// Thread: pure functions, any thread; no allocation but findGrid's output; no throw.

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/store/sample_codec.h"

namespace hybridarm::core::codec {

inline constexpr int kOrders = kMaxPredictorOrder + 1;

/// -0.0, which no count times a step gives, is the count -2^63 in a grid column.
inline constexpr std::uint64_t kNegativeZero = 0x8000000000000000ULL;
inline constexpr std::uint64_t kNegativeZeroCount = 0x8000000000000000ULL;

/// Signed to unsigned, small magnitudes to small numbers: 0, -1, 1, -2 ... -> 0, 1, 2, 3 ...
constexpr std::uint64_t zigzag(std::uint64_t r) noexcept {
  return (r << 1U) ^ static_cast<std::uint64_t>(static_cast<std::int64_t>(r) >> 63);
}
constexpr std::uint64_t unzigzag(std::uint64_t z) noexcept { return (z >> 1U) ^ (0U - (z & 1U)); }

/// Bytes needed for z: 0 for 0, 8 for anything at or above 2^56.
[[nodiscard]] constexpr std::size_t byteWidth(std::uint64_t z) noexcept {
  return static_cast<std::size_t>((std::bit_width(z) + 7) / 8);
}

/// The predictor order 0..3 whose residuals have the fewest significant bits, judged on every
/// fourth block of eight values (the choice only sets the size, never what is decoded).
[[nodiscard]] std::size_t chooseOrder(std::span<const std::uint64_t> words) noexcept;
/// The k-th difference of `words` with zero history, into r (words.size() entries).
void residualsOfOrder(std::span<const std::uint64_t> words, std::size_t k,
                      std::uint64_t* r) noexcept;
/// Undoes residualsOfOrder in place: k running sums in one pass.
void undoDifferences(std::vector<std::uint64_t>& words, std::size_t k) noexcept;

/// The shift s given how many nonzero residuals have 0..64 trailing zero bits, for m residuals.
[[nodiscard]] unsigned chooseShift(const std::array<std::size_t, 65>& trailing,
                                   std::size_t m) noexcept;
/// The number of planes given how many residuals need 0..8 bytes, for m residuals.
[[nodiscard]] std::size_t choosePlanes(const std::array<std::size_t, 9>& widths,
                                       std::size_t m) noexcept;

/// The step of a column of doubles that all are k * step exactly, |k| < 2^40, with the counts
/// in k_out; 0 when the column is no such grid. A `hint` > 0 (the step the column had in its
/// previous chunk) is tried first, by a multiplication per value instead of a division.
[[nodiscard]] double findGrid(std::span<const std::uint64_t> words,
                              std::vector<std::uint64_t>& k_out, double hint = 0.0);
/// Counts back to the doubles' bit patterns, in place.
void toGridValues(std::vector<std::uint64_t>& words, std::uint64_t step_bits) noexcept;

/// Byte planes [0, planes) of m words (plane b holds byte b of every word), and back (the
/// higher bytes zero).
void wordsToPlanes(const std::uint64_t* words, std::size_t m, std::size_t planes,
                   std::uint8_t* out) noexcept;
void planesToWords(const std::uint8_t* in, std::size_t m, std::size_t planes,
                   std::uint64_t* words) noexcept;

}  // namespace hybridarm::core::codec
