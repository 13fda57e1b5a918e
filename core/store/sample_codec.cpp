#include "core/store/sample_codec.h"

#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <new>
#include <string>

#include "core/store/column_transforms.h"
#include "core/store/store_error.h"

namespace hybridarm::core {
namespace {

using namespace codec;  // the codec's own steps

constexpr std::size_t kHeaderBytes = 8;
// A zstd block header is 3 bytes; a flush per plane adds one block each beyond ZSTD_compressBound.
constexpr std::size_t kBlockSlackBytes = 16;

template <typename T>
void appendLe(std::vector<std::uint8_t>& out, T v) {
  for (std::size_t b = 0; b < sizeof(T); ++b)
    out.push_back(static_cast<std::uint8_t>(static_cast<std::uint64_t>(v) >> (8 * b)));
}

template <typename T>
T readLe(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (std::size_t b = 0; b < sizeof(T); ++b) v |= static_cast<std::uint64_t>(p[b]) << (8 * b);
  return static_cast<T>(v);
}

[[noreturn]] void corrupt(const std::string& why) {
  throw StoreError(StoreErrorKind::kCorrupt, "a sample column is damaged: " + why);
}

uInt toUInt(std::size_t n) {
  if (n > std::numeric_limits<uInt>::max())
    throw StoreError(StoreErrorKind::kInvalidArgument, "column too large");
  return static_cast<uInt>(n);
}

}  // namespace

struct ColumnDecoder::Zlib {
  z_stream s{};
};

void appendSameColumn(std::vector<std::uint8_t>& out, int channel_index) {
  if (channel_index < 0 || channel_index > 0xffff) {
    throw StoreError(StoreErrorKind::kInvalidArgument,
                     "channel index " + std::to_string(channel_index) + " is outside 0..65535");
  }
  out.push_back(columnFormat(kCodecZstd, kColumnLayoutSame));
  appendLe(out, static_cast<std::uint16_t>(channel_index));
}

int sameColumnAs(std::span<const std::uint8_t> blob) {
  if (blob.empty() || (blob[0] & 0x0fU) != kColumnLayoutSame) return -1;
  if (blob[0] != columnFormat(kCodecZstd, kColumnLayoutSame) || blob.size() != 3)
    corrupt("a repeated column's blob is not 3 bytes of format 0x13");
  return readLe<std::uint16_t>(blob.data() + 1);
}

void ColumnEncoder::FreeContext::operator()(ZSTD_CCtx_s* c) const noexcept { ZSTD_freeCCtx(c); }

void ColumnDecoder::FreeContext::operator()(ZSTD_DCtx_s* d) const noexcept { ZSTD_freeDCtx(d); }

ColumnEncoder::ColumnEncoder(int zstd_level) : zstd_(ZSTD_createCCtx()) {
  if (!zstd_) throw std::bad_alloc();
  const std::size_t rc = ZSTD_CCtx_setParameter(zstd_.get(), ZSTD_c_compressionLevel, zstd_level);
  if (ZSTD_isError(rc) != 0) {
    throw StoreError(
        StoreErrorKind::kInvalidArgument,
        "zstd refuses level " + std::to_string(zstd_level) + ": " + ZSTD_getErrorName(rc));
  }
}

ColumnEncoder::~ColumnEncoder() = default;

void ColumnEncoder::encode(std::span<const std::uint64_t> words, std::vector<std::uint8_t>& out,
                           bool doubles, double* grid_step) {
  if (words.size() > kMaxStoredSamples) {
    throw StoreError(StoreErrorKind::kInvalidArgument,
                     "a column holds at most " + std::to_string(kMaxStoredSamples) +
                         " values, not " + std::to_string(words.size()));
  }
  const double step =
      doubles ? findGrid(words, grid_, grid_step != nullptr ? *grid_step : 0.0) : 0.0;
  if (grid_step != nullptr) *grid_step = step;
  if (step > 0.0) {
    encodeWords(grid_, out, true, step);
  } else {
    encodeWords(words, out, false, 0.0);
  }
}

void ColumnEncoder::encodeWords(std::span<const std::uint64_t> words,
                                std::vector<std::uint8_t>& out, bool grid, double step) {
  const std::size_t n = words.size();
  const std::size_t k = chooseOrder(words);
  const std::size_t m = n - k;
  residuals_.resize(n);
  coded_.resize(n);
  residualsOfOrder(words, k, residuals_.data());
  const auto [shift, planes] = codeResiduals(k);
  planes_.resize(planes * m);
  wordsToPlanes(coded_.data() + k, m, planes, planes_.data());

  const std::uint64_t* r = residuals_.data();
  out.push_back(columnFormat(kCodecZstd, grid ? kColumnLayoutGrid : kColumnLayoutPlain));
  out.push_back(static_cast<std::uint8_t>(k));
  out.push_back(static_cast<std::uint8_t>(shift));
  out.push_back(static_cast<std::uint8_t>(planes));
  appendLe(out, static_cast<std::uint32_t>(exception_index_.size()));
  if (grid) appendLe(out, std::bit_cast<std::uint64_t>(step));
  for (std::size_t i = 0; i < k; ++i) appendLe(out, r[i]);
  for (const std::uint32_t e : exception_index_) appendLe(out, e);
  for (const std::uint32_t e : exception_index_) appendLe(out, r[e]);
  if (planes * m > 0) compressPlanes(out, planes, m);
}

namespace {

/// The trailing zero bits all residuals r[k..n) share often enough to shift them out.
unsigned residualShift(const std::uint64_t* r, std::size_t k, std::size_t n) {
  const std::size_t m = n - k;
  std::uint64_t all = 0;
  std::size_t odd = 0;
  for (std::size_t i = k; i < n; ++i) {
    all |= r[i];
    odd += static_cast<std::size_t>(r[i] & 1U);
  }
  // Most columns share no trailing zeros (many odd residuals), and all-zero residuals need no
  // shift: then the trailing-zero histogram has nothing to choose.
  const bool no_gain = all == 0 || ((all & 1U) != 0 && odd * 100 > m);
  if (no_gain) return 0;
  std::array<std::size_t, 65> trailing{};  // nonzero residuals by trailing zero bits
  for (std::size_t i = k; i < n; ++i) {
    if (r[i] != 0) ++trailing[static_cast<std::size_t>(std::countr_zero(r[i]))];
  }
  return chooseShift(trailing, m);
}

}  // namespace

std::pair<unsigned, std::size_t> ColumnEncoder::codeResiduals(std::size_t k) {
  const std::size_t n = residuals_.size();
  const std::size_t m = n - k;
  const std::uint64_t* r = residuals_.data();
  std::uint64_t* z = coded_.data();
  const unsigned shift = residualShift(r, k, n);
  // The histogram of byte widths 0..8, counted in nine 7-bit fields of one register (a
  // histogram in memory waits on its own increments when widths repeat) and emptied every 127
  // values, before a field can overflow.
  std::array<std::size_t, 9> widths{};
  std::uint64_t packed = 0;
  const auto flush = [&] {
    for (std::size_t w = 0; w < widths.size(); ++w) widths[w] += (packed >> (7 * w)) & 0x7fU;
    packed = 0;
  };
  bool misfits = false;
  const std::uint64_t shift_mask = shift == 0 ? 0 : (std::uint64_t{1} << shift) - 1;
  for (std::size_t start = k; start < n; start += 127) {
    const std::size_t end = std::min(n, start + 127);
    if (shift == 0) {
      for (std::size_t i = start; i < end; ++i) {
        z[i] = zigzag(r[i]);
        packed += std::uint64_t{1} << (7 * byteWidth(z[i]));
      }
    } else {
      for (std::size_t i = start; i < end; ++i) {
        z[i] = zigzag(static_cast<std::uint64_t>(static_cast<std::int64_t>(r[i]) >> shift));
        const bool fits = (r[i] & shift_mask) == 0;
        misfits = misfits || !fits;
        packed += std::uint64_t{1} << (7 * (fits ? byteWidth(z[i]) : 0));
      }
    }
    flush();
  }
  const std::size_t planes = choosePlanes(widths, m);
  exception_index_.clear();
  const std::uint64_t too_wide = planes >= 8 ? 0 : ~std::uint64_t{0} << (8 * planes);
  std::size_t wider = 0;
  for (std::size_t w = planes + 1; w < widths.size(); ++w) wider += widths[w];
  if (misfits || wider != 0) {
    for (std::size_t i = k; i < n; ++i) {
      if ((r[i] & shift_mask) != 0 || (z[i] & too_wide) != 0) {
        exception_index_.push_back(static_cast<std::uint32_t>(i));
        z[i] = 0;
      }
    }
  }
  return {shift, planes};
}

void ColumnEncoder::compressPlanes(std::vector<std::uint8_t>& out, std::size_t planes,
                                   std::size_t m) {
  ZSTD_CCtx* c = zstd_.get();
  const auto check = [](std::size_t rc) {
    if (ZSTD_isError(rc) != 0)
      throw StoreError(StoreErrorKind::kDatabase, std::string("zstd: ") + ZSTD_getErrorName(rc));
    return rc;
  };
  check(ZSTD_CCtx_reset(c, ZSTD_reset_session_only));
  check(ZSTD_CCtx_setPledgedSrcSize(c, planes * m));  // the frame says its size: Python reads it
  const std::size_t start = out.size();
  const std::size_t capacity = ZSTD_compressBound(planes * m) + kBlockSlackBytes * planes;
  out.resize(start + capacity);
  ZSTD_outBuffer dst{out.data() + start, capacity, 0};
  // A flush ends a block: each plane gets its own literal statistics (or is stored raw when it
  // is noise), as the low mantissa bytes and the sparse high bytes of a column differ most.
  for (std::size_t p = 0; p < planes; ++p) {
    ZSTD_inBuffer src{planes_.data() + p * m, m, 0};
    const ZSTD_EndDirective mode = p + 1 == planes ? ZSTD_e_end : ZSTD_e_flush;
    while (check(ZSTD_compressStream2(c, &dst, &src, mode)) != 0) {
      if (dst.pos == dst.size)
        throw StoreError(StoreErrorKind::kDatabase, "zstd: the column's buffer is too small");
    }
  }
  out.resize(start + dst.pos);
}

ColumnDecoder::ColumnDecoder() : z_(std::make_unique<Zlib>()), zstd_(ZSTD_createDCtx()) {
  if (!zstd_) throw std::bad_alloc();
  if (inflateInit2(&z_->s, -15) != Z_OK) throw std::bad_alloc();
}

ColumnDecoder::~ColumnDecoder() { inflateEnd(&z_->s); }

void ColumnDecoder::decode(std::span<const std::uint8_t> blob, std::size_t count,
                           std::vector<std::uint64_t>& out) {
  if (count > kMaxStoredSamples) {
    corrupt("it is said to hold " + std::to_string(count) + " values, more than the " +
            std::to_string(kMaxStoredSamples) + " a column may hold");
  }
  if (blob.size() < kHeaderBytes) corrupt("the blob is too short");
  const std::uint8_t codec = blob[0] >> 4U;
  const std::uint8_t layout = blob[0] & 0x0fU;
  if (layout == kColumnLayoutSame)
    corrupt("the column repeats channel " + std::to_string(sameColumnAs(blob)) + " of its chunk");
  if ((codec != kCodecDeflate && codec != kCodecZstd) ||
      (layout != kColumnLayoutPlain && layout != kColumnLayoutGrid))
    corrupt("unknown format " + std::to_string(blob[0]));
  const bool grid = layout == kColumnLayoutGrid;
  const std::size_t header = grid ? kHeaderBytes + 8 : kHeaderBytes;
  if (blob.size() < header) corrupt("the blob is too short");
  const std::size_t k = blob[1];
  const unsigned shift = blob[2];
  const std::size_t planes = blob[3];
  const std::size_t e = readLe<std::uint32_t>(blob.data() + 4);
  if (k > static_cast<std::size_t>(kMaxPredictorOrder) || shift > 63 || planes > 8 || k > count ||
      e > count) {
    corrupt("bad header");
  }
  const std::size_t positions = header + 8 * k;
  const std::size_t values = positions + 4 * e;
  const std::size_t stream = values + 8 * e;
  if (blob.size() < stream) corrupt("the blob is too short");
  const std::size_t m = count - k;
  // Grown, never shrunk: columns of a chunk differ in size, and resize() would zero each time.
  if (planes_.size() < std::max<std::size_t>(planes * m, 1))
    planes_.resize(std::max<std::size_t>(planes * m, 1));

  decompressPlanes(codec, blob.subspan(stream), planes * m);

  out.resize(count);
  for (std::size_t i = 0; i < k; ++i) out[i] = readLe<std::uint64_t>(blob.data() + header + 8 * i);
  std::uint64_t* dst = out.data() + k;
  planesToWords(planes_.data(), m, planes, dst);
  if (planes != 0 || shift != 0) {
    for (std::size_t i = 0; i < m; ++i) dst[i] = unzigzag(dst[i]) << shift;
  }
  for (std::size_t j = 0; j < e; ++j) {
    const auto index = readLe<std::uint32_t>(blob.data() + positions + 4 * j);
    if (index < k || index >= count) corrupt("an exception lies outside the column");
    out[index] = readLe<std::uint64_t>(blob.data() + values + 8 * j);
  }
  undoDifferences(out, k);
  if (grid) toGridValues(out, readLe<std::uint64_t>(blob.data() + kHeaderBytes));
}

}  // namespace hybridarm::core

namespace hybridarm::core {

void ColumnDecoder::decompressPlanes(std::uint8_t codec, std::span<const std::uint8_t> stream,
                                     std::size_t size) {
  const std::string holds = "the planes' stream does not hold " + std::to_string(size) + " bytes";
  if (codec == kCodecZstd) {
    if (size == 0) {
      if (!stream.empty()) corrupt(holds);
      return;
    }
    // The capacity is the expected size: a frame that says more fails instead of allocating.
    const std::size_t rc =
        ZSTD_decompressDCtx(zstd_.get(), planes_.data(), size, stream.data(), stream.size());
    if (ZSTD_isError(rc) != 0) corrupt(holds + " (zstd: " + ZSTD_getErrorName(rc) + ")");
    if (rc != size) corrupt(holds);
    return;
  }
  z_stream& s = z_->s;
  inflateReset(&s);
  // zlib's API takes a non-const input pointer but never writes through it.
  s.next_in = const_cast<Bytef*>(stream.data());
  s.avail_in = toUInt(stream.size());
  s.next_out = planes_.data();
  s.avail_out = toUInt(std::max<std::size_t>(size, 1));
  const int rc = inflate(&s, Z_FINISH);
  if (rc != Z_STREAM_END || s.total_out != size || s.avail_in != 0) corrupt(holds + " (inflate)");
}

}  // namespace hybridarm::core
