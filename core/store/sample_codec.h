#pragma once
/// The lossless column codec of sample chunks and black boxes (docs/storage.md, "Column
/// encoding"). A column of n 64-bit words is predicted by its k-th difference (k = 0..3, chosen
/// per column for the fewest significant bits; wrapping integer arithmetic on the words, so any
/// bit pattern round-trips). The residuals lose the s trailing zero bits they share (values on a
/// binary grid) and are zigzag-coded; byte planes 0..p-1 of the result (byte b of every residual,
/// least significant plane first) are compressed. The few residuals that would need more planes
/// or more bits (a double changing sign, a jump) are kept whole as exceptions. A column of
/// doubles that all are exact multiples of one step, v = k * step in IEEE double arithmetic
/// (sensor counts times their scale: an encoder, a drive's torque or velocity), is stored as the
/// integers k and the step (layout 2), after checking every value bit for bit; the count -2^63
/// stands for -0.0. Blob, little-endian: [u8 format][u8 k][u8 s][u8 p][u32 e]
///   [layout 2 only: f64 step][k x u64: residuals 0..k-1]
///   [e x u32: sample index of each exception][e x u64: its residual]
///   [the planes' stream: p planes x (n - k) bytes, residuals k..n-1, zigzag(r >> s)].
/// format = codec id x 16 + layout (1 plain, 2 grid). Codec 0 (formats 1, 2, every database
/// written before #18): the stream is raw deflate (RFC 1951), read with zlib's inflate. Codec 1
/// (formats 0x11, 0x12, what the encoder writes): the stream is one zstd frame with its content
/// size, each plane flushed as a block of its own (its own statistics), and no stream at all when
/// there are no plane bytes. A chunk column whose words are those of an earlier column of the
/// same chunk, bit for bit (a command that repeats a controller output, antagonist valve
/// openings), is stored as [u8 0x13][u16 channel_index of that column] (layout 3; never in a
/// black box, never a chain). Decoding needs zlib and libzstd: numpy with python3-zstandard does
/// it in a few dozen lines (docs/storage.md).
/// Thread: an encoder or decoder object belongs to one thread; it keeps its zstd (and zlib)
/// contexts and its buffers between calls, so a recorder allocates nothing in steady state.
/// Throws StoreError (kCorrupt from decode for a damaged blob), std::bad_alloc.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <utility>
#include <vector>

struct ZSTD_CCtx_s;
struct ZSTD_DCtx_s;

namespace hybridarm::core {

inline constexpr std::uint8_t kColumnLayoutPlain = 1;
inline constexpr std::uint8_t kColumnLayoutGrid = 2;
inline constexpr std::uint8_t kColumnLayoutSame = 3;
inline constexpr std::uint8_t kCodecDeflate = 0;
inline constexpr std::uint8_t kCodecZstd = 1;
inline constexpr int kMaxPredictorOrder = 3;
/// Samples of a chunk or a black box at most (8 chunks of kDefaultChunkSamples; a 2.5 s black
/// box at 20 kHz). The writer refuses more, and a reader refuses a larger sample_count as damaged
/// before it allocates for it: a forged count must not make it allocate gigabytes (#18).
inline constexpr std::size_t kMaxStoredSamples = 65536;
/// The zstd level of new columns: docs/performance.md ("Session store") has the measurement.
inline constexpr int kZstdLevel = 1;

[[nodiscard]] constexpr std::uint8_t columnFormat(std::uint8_t codec, std::uint8_t layout) {
  return static_cast<std::uint8_t>(codec * 16 + layout);
}

/// Appends the layout-3 blob: the same words as the chunk's column of `channel_index`.
void appendSameColumn(std::vector<std::uint8_t>& out, int channel_index);
/// The channel_index a layout-3 blob repeats, or -1 for a blob of its own. Throws StoreError
/// kCorrupt for a layout-3 blob of the wrong size.
[[nodiscard]] int sameColumnAs(std::span<const std::uint8_t> blob);

class ColumnEncoder {
 public:
  /// `zstd_level` as ZSTD_c_compressionLevel takes it (negative: faster, larger).
  explicit ColumnEncoder(int zstd_level = kZstdLevel);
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
  struct FreeContext {
    void operator()(ZSTD_CCtx_s* c) const noexcept;
  };
  void encodeWords(std::span<const std::uint64_t> words, std::vector<std::uint8_t>& out, bool grid,
                   double step);
  /// Shifts and zigzags residuals_[k..] into coded_, picks the planes, lists the exceptions.
  std::pair<unsigned, std::size_t> codeResiduals(std::size_t k);
  /// Appends planes_ (`planes` of m bytes) as one zstd frame, a block per plane.
  void compressPlanes(std::vector<std::uint8_t>& out, std::size_t planes, std::size_t m);

  std::unique_ptr<ZSTD_CCtx_s, FreeContext> zstd_;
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
  /// kCorrupt when the blob is not a valid encoding of `count` words, and for a layout-3 blob
  /// (the caller decodes the column it names: sameColumnAs()).
  void decode(std::span<const std::uint8_t> blob, std::size_t count,
              std::vector<std::uint64_t>& out);

 private:
  struct Zlib;
  struct FreeContext {
    void operator()(ZSTD_DCtx_s* d) const noexcept;
  };
  /// Decompresses the planes' stream of a blob of `codec` into planes_[0, size).
  void decompressPlanes(std::uint8_t codec, std::span<const std::uint8_t> stream, std::size_t size);

  std::unique_ptr<Zlib> z_;
  std::unique_ptr<ZSTD_DCtx_s, FreeContext> zstd_;
  std::vector<std::uint8_t> planes_;
};

}  // namespace hybridarm::core
