#pragma once
/// The lossless column codec of sample chunks and black boxes (docs/storage.md, "Column
/// encoding"). A column of n 64-bit words is predicted by its k-th difference (k = 0..3, chosen
/// per column for the fewest significant bits; wrapping integer arithmetic on the words, so any
/// bit pattern round-trips). The residuals lose the s trailing zero bits they share (values on a
/// binary grid) and are zigzag-coded; byte planes 0..p-1 of the result (byte b of every residual,
/// least significant plane first) are deflated (raw deflate, RFC 1951, by our own block writer,
/// deflate_writer.h; planes of noise go in stored blocks). The few residuals that would need more
/// planes or more bits (a double changing sign, a jump) are kept whole as exceptions. A column of
/// doubles that all are exact multiples of one step, v = k * step in IEEE double arithmetic (sensor
/// counts times their scale: an encoder, a drive's torque or velocity), is stored as the integers k
/// and the step (format 2), after checking every value bit for bit; the count -2^63 stands for
/// -0.0. Blob, little-endian: [u8 format: 1, or 2 for a grid][u8 k][u8 s][u8 p][u32 e]
///   [format 2 only: f64 step][k x u64: residuals 0..k-1]
///   [e x u32: sample index of each exception][e x u64: its residual]
///   [raw deflate of p planes x (n - k) bytes: residuals k..n-1, zigzag(r >> s)].
/// Decoding needs nothing but zlib: numpy does it in a dozen lines (docs/storage.md).
/// Thread: an encoder or decoder object belongs to one thread; it keeps its deflate writer's or
/// zlib's state and its buffers between calls so a recorder allocates nothing in steady state.
/// Throws StoreError (kCorrupt from decode for a damaged blob), std::bad_alloc.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <utility>
#include <vector>

namespace hybridarm::core {
namespace codec {
class DeflateWriter;
}

inline constexpr std::uint8_t kColumnFormat = 1;
inline constexpr std::uint8_t kColumnFormatGrid = 2;
inline constexpr int kMaxPredictorOrder = 3;

class ColumnEncoder {
 public:
  ColumnEncoder();
  ColumnEncoder(const ColumnEncoder&) = delete;
  ColumnEncoder& operator=(const ColumnEncoder&) = delete;
  ~ColumnEncoder();

  /// Appends the blob for `words` to `out`. With `doubles` the words are IEEE doubles' bit
  /// patterns and may be stored as a grid. A `grid_step` carries a channel's grid step from one
  /// of its columns to the next (0 for none): tried first, it saves time, never changes what is
  /// decoded; it is updated to this column's step.
  void encode(std::span<const std::uint64_t> words, std::vector<std::uint8_t>& out,
              bool doubles = false, double* grid_step = nullptr);

 private:
  void encodeWords(std::span<const std::uint64_t> words, std::vector<std::uint8_t>& out, bool grid,
                   double step);
  /// Shifts and zigzags residuals_[k..] into coded_, picks the planes, lists the exceptions.
  std::pair<unsigned, std::size_t> codeResiduals(std::size_t k);
  /// Appends planes [first, planes) of planes_ as deflate blocks, the last one final.
  void deflatePlanes(std::vector<std::uint8_t>& out, std::size_t first, std::size_t planes,
                     std::size_t m);

  std::unique_ptr<codec::DeflateWriter> deflate_;
  std::vector<std::uint64_t> grid_;       // the integers k of a grid column
  std::vector<std::uint64_t> residuals_;  // the prediction residuals r
  std::vector<std::uint64_t> coded_;      // zigzag(r >> s)
  std::vector<std::uint32_t> exception_index_;
  std::vector<std::uint8_t> planes_;
};

class ColumnDecoder {
 public:
  ColumnDecoder();
  ColumnDecoder(const ColumnDecoder&) = delete;
  ColumnDecoder& operator=(const ColumnDecoder&) = delete;
  ~ColumnDecoder();

  /// Decodes a blob holding `count` words into `out` (resized to count). Throws StoreError
  /// kCorrupt when the blob is not a valid encoding of `count` words.
  void decode(std::span<const std::uint8_t> blob, std::size_t count,
              std::vector<std::uint64_t>& out);

 private:
  struct Zlib;
  std::unique_ptr<Zlib> z_;
  std::vector<std::uint8_t> planes_;
};

}  // namespace hybridarm::core
