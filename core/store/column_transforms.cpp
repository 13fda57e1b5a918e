#include "core/store/column_transforms.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

namespace hybridarm::core::codec {
namespace {

constexpr std::size_t kExceptionBytes = 12;  // u32 index + u64 residual
// What a byte of a plane costs once coded, against an exception's 12 raw bytes: a plane is
// dropped when fewer than about 2 % of the residuals need it (calibrated with deflate before
// #18 and kept for zstd).
constexpr double kPlaneByteCost = 0.25;

}  // namespace

// The order whose residuals have the fewest significant bits, estimated per block of eight
// values (the bit width of their OR), from the fourth value on; every fourth block is enough to
// tell a smooth signal from a noisy one at a quarter of the cost.
std::size_t chooseOrder(std::span<const std::uint64_t> words) noexcept {
  constexpr std::size_t kBlockStride = 32;
  const std::size_t n = words.size();
  if (n <= static_cast<std::size_t>(kMaxPredictorOrder)) return 0;
  std::array<std::uint64_t, kOrders> cost{};
  for (std::size_t start = kMaxPredictorOrder; start < n; start += kBlockStride) {
    const std::size_t end = std::min(n, start + 8);
    std::uint64_t p1 = words[start - 1];
    std::uint64_t p2 = words[start - 2];
    std::uint64_t p3 = words[start - 3];
    std::uint64_t b0 = 0;
    std::uint64_t b1 = 0;
    std::uint64_t b2 = 0;
    std::uint64_t b3 = 0;
    for (std::size_t i = start; i < end; ++i) {
      const std::uint64_t w = words[i];
      const std::uint64_t d1 = w - p1;
      const std::uint64_t d2 = d1 - (p1 - p2);
      const std::uint64_t d3 = d2 - ((p1 - p2) - (p2 - p3));
      b0 |= zigzag(w);
      b1 |= zigzag(d1);
      b2 |= zigzag(d2);
      b3 |= zigzag(d3);
      p3 = p2;
      p2 = p1;
      p1 = w;
    }
    cost[0] += static_cast<std::uint64_t>(std::bit_width(b0));
    cost[1] += static_cast<std::uint64_t>(std::bit_width(b1));
    cost[2] += static_cast<std::uint64_t>(std::bit_width(b2));
    cost[3] += static_cast<std::uint64_t>(std::bit_width(b3));
  }
  std::size_t best = 0;
  for (std::size_t k = 1; k < cost.size(); ++k) {
    if (cost[k] < cost[best]) best = k;
  }
  return best;
}

// Residuals of order k into r, with zero history before the first word.
void residualsOfOrder(std::span<const std::uint64_t> words, std::size_t k,
                      std::uint64_t* r) noexcept {
  const std::size_t n = words.size();
  const std::uint64_t* w = words.data();
  switch (k) {
    case 0:
      std::copy(w, w + n, r);
      break;
    case 1:
      r[0] = w[0];
      for (std::size_t i = 1; i < n; ++i) r[i] = w[i] - w[i - 1];
      break;
    case 2:
      r[0] = w[0];
      r[1] = w[1] - 2 * w[0];
      for (std::size_t i = 2; i < n; ++i) r[i] = w[i] - 2 * w[i - 1] + w[i - 2];
      break;
    default:
      r[0] = w[0];
      r[1] = w[1] - 3 * w[0];
      r[2] = w[2] - 3 * w[1] + 3 * w[0];
      for (std::size_t i = 3; i < n; ++i) r[i] = w[i] - 3 * w[i - 1] + 3 * w[i - 2] - w[i - 3];
      break;
  }
}

// The shift s: dropping s trailing bits saves s/8 plane bytes per residual, against an
// exception for each nonzero residual that has fewer trailing zero bits.
unsigned chooseShift(const std::array<std::size_t, 65>& trailing, std::size_t m) noexcept {
  unsigned best_shift = 0;
  double best = 0.0;
  std::size_t below = 0;
  for (unsigned s = 1; s < 64; ++s) {
    below += trailing[s - 1];
    const double gain = kPlaneByteCost * static_cast<double>(m) * s / 8.0 -
                        static_cast<double>(kExceptionBytes * below);
    if (gain > best) {
      best = gain;
      best_shift = s;
    }
  }
  return best_shift;
}

// The planes p: one plane fewer costs an exception for each residual that needed it.
std::size_t choosePlanes(const std::array<std::size_t, 9>& widths, std::size_t m) noexcept {
  std::size_t planes = 8;
  std::size_t above = 0;
  double best = kPlaneByteCost * static_cast<double>(8 * m);
  for (std::size_t p = 8; p-- > 0;) {
    above += widths[p + 1];
    const double cost =
        kPlaneByteCost * static_cast<double>(p * m) + static_cast<double>(kExceptionBytes * above);
    if (cost <= best) {
      best = cost;
      planes = p;
    }
  }
  return planes;
}

// The step of a column of doubles that are all k * step exactly (k an integer below 2^40, so
// that the integers compress), or 0. The step is estimated from the smallest nonzero difference
// and the largest value; each candidate is checked on every value, bit for bit, and a column of
// noise fails on its first values.

namespace {

constexpr double kMaxCount = 1099511627776.0;  // 2^40

// Whether every value is k * step exactly, with the counts k in k_out (sized). The count is
// v * (1 / step) rounded: for a value on the grid it lies within ulps of an integer, and the
// product check below catches a miss.
bool onGrid(std::span<const std::uint64_t> words, double step, std::uint64_t* k_out) noexcept {
  const double inverse = 1.0 / step;
  for (std::size_t i = 0; i < words.size(); ++i) {
    const std::uint64_t w = words[i];
    if (w == kNegativeZero) {
      k_out[i] = kNegativeZeroCount;
      continue;
    }
    const double q = std::bit_cast<double>(w) * inverse;
    if (!(std::fabs(q) <= kMaxCount)) return false;
    const auto ki = static_cast<std::int64_t>(q + (q >= 0.0 ? 0.5 : -0.5));
    if (std::bit_cast<std::uint64_t>(static_cast<double>(ki) * step) != w) return false;
    k_out[i] = static_cast<std::uint64_t>(ki);
  }
  return true;
}

}  // namespace

double findGrid(std::span<const std::uint64_t> words, std::vector<std::uint64_t>& k_out,
                double hint) {
  if (words.size() < 16) return 0.0;
  if (hint > 0.0) {
    k_out.resize(words.size());
    if (onGrid(words, hint, k_out.data())) return hint;
  }
  double largest = 0.0;
  double smallest_step = std::numeric_limits<double>::infinity();
  double previous = std::bit_cast<double>(words[0]);
  for (const std::uint64_t w : words) {
    const double v = std::bit_cast<double>(w);
    if (!std::isfinite(v)) return 0.0;
    const double d = std::fabs(v - previous);
    if (d > 0.0 && d < smallest_step) smallest_step = d;
    if (std::fabs(v) > std::fabs(largest)) largest = v;
    previous = v;
  }
  if (!(smallest_step < std::numeric_limits<double>::infinity()) || largest == 0.0) return 0.0;
  const double k_largest = std::round(largest / smallest_step);
  if (k_largest == 0.0 || std::fabs(k_largest) > kMaxCount) return 0.0;
  // The estimate is within two ulps of the step: largest = fl(k * step) and the division round.
  const double estimate = largest / k_largest;
  const double down = std::nextafter(estimate, 0.0);
  const double up = std::nextafter(estimate, 2.0 * estimate);
  k_out.resize(words.size());
  for (const double step :
       {estimate, down, up, std::nextafter(down, 0.0), std::nextafter(up, 2.0 * up)}) {
    // Checked as the decoder computes it: from the integer, so that -0.0 is no multiple.
    if (step > 0.0 && onGrid(words, step, k_out.data())) return step;
  }
  return 0.0;
}

namespace {

// Transposes an 8 x 8 matrix of bytes held as eight little-endian words (x[r] byte c becomes
// x[c] byte r) by three rounds of block swaps: eight values' words to eight planes' bytes and
// back in about ten operations per value, where a byte loop takes three per value and plane.
void transpose8x8(std::array<std::uint64_t, 8>& x) noexcept {
  constexpr std::uint64_t kHalves = 0x00000000ffffffffULL;
  constexpr std::uint64_t kQuarters = 0x0000ffff0000ffffULL;
  constexpr std::uint64_t kBytes = 0x00ff00ff00ff00ffULL;
  std::uint64_t t = 0;
  // Written out: as a loop over (a, b, shift, mask) GCC keeps it a call with variable shifts.
  t = ((x[0] >> 32U) ^ x[4]) & kHalves, x[4] ^= t, x[0] ^= t << 32U;
  t = ((x[1] >> 32U) ^ x[5]) & kHalves, x[5] ^= t, x[1] ^= t << 32U;
  t = ((x[2] >> 32U) ^ x[6]) & kHalves, x[6] ^= t, x[2] ^= t << 32U;
  t = ((x[3] >> 32U) ^ x[7]) & kHalves, x[7] ^= t, x[3] ^= t << 32U;
  t = ((x[0] >> 16U) ^ x[2]) & kQuarters, x[2] ^= t, x[0] ^= t << 16U;
  t = ((x[1] >> 16U) ^ x[3]) & kQuarters, x[3] ^= t, x[1] ^= t << 16U;
  t = ((x[4] >> 16U) ^ x[6]) & kQuarters, x[6] ^= t, x[4] ^= t << 16U;
  t = ((x[5] >> 16U) ^ x[7]) & kQuarters, x[7] ^= t, x[5] ^= t << 16U;
  t = ((x[0] >> 8U) ^ x[1]) & kBytes, x[1] ^= t, x[0] ^= t << 8U;
  t = ((x[2] >> 8U) ^ x[3]) & kBytes, x[3] ^= t, x[2] ^= t << 8U;
  t = ((x[4] >> 8U) ^ x[5]) & kBytes, x[5] ^= t, x[4] ^= t << 8U;
  t = ((x[6] >> 8U) ^ x[7]) & kBytes, x[7] ^= t, x[6] ^= t << 8U;
}

}  // namespace

// Planes [0, planes) of m words: plane b holds byte b of every word.
void wordsToPlanes(const std::uint64_t* words, std::size_t m, std::size_t planes,
                   std::uint8_t* out) noexcept {
  std::size_t i = 0;
  if (planes >= 3) {
    std::array<std::uint64_t, 8> x{};
    for (; i + 8 <= m; i += 8) {
      std::memcpy(x.data(), words + i, sizeof x);
      transpose8x8(x);
      for (std::size_t b = 0; b < planes; ++b) std::memcpy(out + b * m + i, &x[b], 8);
    }
  }
  for (std::size_t b = 0; b < planes; ++b) {
    const unsigned bits = 8U * static_cast<unsigned>(b);
    for (std::size_t j = i; j < m; ++j)
      out[b * m + j] = static_cast<std::uint8_t>(words[j] >> bits);
  }
}

// The inverse: m words from planes [0, planes), the higher bytes zero.
void planesToWords(const std::uint8_t* in, std::size_t m, std::size_t planes,
                   std::uint64_t* words) noexcept {
  std::size_t i = 0;
  if (planes >= 3) {
    std::array<std::uint64_t, 8> x{};
    for (; i + 8 <= m; i += 8) {
      for (std::size_t b = 0; b < 8; ++b) {
        x[b] = 0;
        if (b < planes) std::memcpy(&x[b], in + b * m + i, 8);
      }
      transpose8x8(x);
      std::memcpy(words + i, x.data(), sizeof x);
    }
  }
  switch (planes) {
    case 0:
      std::fill(words + i, words + m, 0U);
      break;
    case 1:
      for (std::size_t j = i; j < m; ++j) words[j] = in[j];
      break;
    case 2:
      for (std::size_t j = i; j < m; ++j)
        words[j] = in[j] | static_cast<std::uint64_t>(in[m + j]) << 8U;
      break;
    default:
      for (std::size_t j = i; j < m; ++j) {
        std::uint64_t w = 0;
        for (std::size_t b = 0; b < planes; ++b)
          w |= static_cast<std::uint64_t>(in[b * m + j]) << (8 * b);
        words[j] = w;
      }
      break;
  }
}

// Counts back to doubles: k * step, the IEEE product the encoder checked.
void toGridValues(std::vector<std::uint64_t>& out, std::uint64_t step_bits) noexcept {
  const auto step = std::bit_cast<double>(step_bits);
  for (std::uint64_t& w : out) {
    w = w == kNegativeZeroCount ? kNegativeZero
                                : std::bit_cast<std::uint64_t>(
                                      static_cast<double>(static_cast<std::int64_t>(w)) * step);
  }
}

// Undoes the k-th difference: k running sums, in one pass.
void undoDifferences(std::vector<std::uint64_t>& out, std::size_t k) noexcept {
  std::uint64_t a = 0;
  std::uint64_t b = 0;
  std::uint64_t c = 0;
  switch (k) {
    case 1:
      for (std::uint64_t& w : out) w = a += w;
      break;
    case 2:
      for (std::uint64_t& w : out) w = b += a += w;
      break;
    case 3:
      for (std::uint64_t& w : out) w = c += b += a += w;
      break;
    default:
      break;
  }
}

}  // namespace hybridarm::core::codec
