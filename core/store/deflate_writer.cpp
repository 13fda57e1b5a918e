#include "core/store/deflate_writer.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <span>

namespace hybridarm::core::codec {
namespace {

constexpr std::size_t kMinMatch = 3;
constexpr std::size_t kMaxMatch = 258;
constexpr std::uint16_t kEndOfBlock = 256;
constexpr std::size_t kStoredMax = 65535;
constexpr std::size_t kLitCodes = 286;
constexpr std::size_t kCodeLengthCodes = 19;
// RFC 1951 3.2.7: the order in which the code-length code's lengths are sent.
constexpr std::array<std::uint8_t, kCodeLengthCodes> kCodeLengthOrder = {
    16, 17, 18, 0, 8, 7, 9, 6, 10, 5, 11, 4, 12, 3, 13, 2, 14, 1, 15};

// RFC 1951 3.2.5: lengths 3..258 as symbol 257 + i, with extra bits on top of a base.
struct LengthCode {
  std::uint16_t symbol;
  std::uint16_t extra;
};

constexpr std::array<LengthCode, kMaxMatch + 1> makeLengthCodes() {
  constexpr std::array<std::uint16_t, 29> base = {3,  4,  5,  6,   7,   8,   9,   10,  11, 13,
                                                  15, 17, 19, 23,  27,  31,  35,  43,  51, 59,
                                                  67, 83, 99, 115, 131, 163, 195, 227, 258};
  std::array<LengthCode, kMaxMatch + 1> table{};
  for (std::size_t i = 0; i < base.size(); ++i) {
    const std::size_t last = i + 1 < base.size() ? base[i + 1] - 1U : kMaxMatch;
    // 258 has a code of its own (285); 284's range ends at 257.
    for (std::size_t len = base[i]; len <= std::min(last, kMaxMatch); ++len) {
      if (i + 1 < base.size() && len == kMaxMatch) continue;
      table[len] = {static_cast<std::uint16_t>(257 + i), static_cast<std::uint16_t>(len - base[i])};
    }
  }
  return table;
}
constexpr std::array<LengthCode, kMaxMatch + 1> kLengthCodes = makeLengthCodes();

// Extra bits of length symbol 257..285: none up to 264 and for 285, then one more every four.
constexpr unsigned lengthExtraBits(std::size_t symbol) {
  return symbol < 265 || symbol == 285 ? 0U : static_cast<unsigned>(symbol - 261) / 4U;
}

constexpr std::array<std::uint8_t, 256> makeByteReversal() {
  std::array<std::uint8_t, 256> table{};
  for (unsigned v = 0; v < 256; ++v) {
    unsigned r = 0;
    for (unsigned b = 0; b < 8; ++b) r |= ((v >> b) & 1U) << (7 - b);
    table[v] = static_cast<std::uint8_t>(r);
  }
  return table;
}
constexpr std::array<std::uint8_t, 256> kByteReversal = makeByteReversal();

// The `length` low bits of `code` in reverse order.
std::uint16_t reverseBits(std::uint16_t code, unsigned length) {
  const unsigned r16 =
      static_cast<unsigned>(kByteReversal[code & 0xffU]) << 8U | kByteReversal[code >> 8U];
  return static_cast<std::uint16_t>(r16 >> (16U - length));
}

// Canonical codes (RFC 1951 3.2.2), bit-reversed: deflate sends a code's bits from its first
// (most significant) bit on, into a stream filled from the least significant bit.
void canonicalCodes(const std::uint8_t* lengths, std::size_t count, std::uint16_t* codes) {
  std::array<std::uint16_t, kMaxCodeBits + 1> per_length{};
  for (std::size_t s = 0; s < count; ++s) ++per_length[lengths[s]];
  per_length[0] = 0;
  std::array<std::uint16_t, kMaxCodeBits + 2> next{};
  std::uint16_t code = 0;
  for (std::size_t bits = 1; bits <= kMaxCodeBits; ++bits) {
    code = static_cast<std::uint16_t>((code + per_length[bits - 1]) << 1U);
    next[bits] = code;
  }
  for (std::size_t s = 0; s < count; ++s) {
    if (lengths[s] != 0) codes[s] = reverseBits(next[lengths[s]]++, lengths[s]);
  }
}

// Moffat and Katajainen's in-place computation of optimal code lengths: `a` holds n >= 2
// frequencies in ascending order and ends holding their code lengths (non-increasing).
void inPlaceCodeLengths(std::uint64_t* a, std::ptrdiff_t n) {
  // Phase 1: build the tree; internal nodes overwrite the leaves they consumed, each parked
  // node's slot then points at its parent.
  a[0] += a[1];
  std::ptrdiff_t root = 0;
  std::ptrdiff_t leaf = 2;
  for (std::ptrdiff_t next = 1; next < n - 1; ++next) {
    if (leaf >= n || a[root] < a[leaf]) {
      a[next] = a[root];
      a[root++] = static_cast<std::uint64_t>(next);
    } else {
      a[next] = a[leaf++];
    }
    if (leaf >= n || (root < next && a[root] < a[leaf])) {
      a[next] += a[root];
      a[root++] = static_cast<std::uint64_t>(next);
    } else {
      a[next] += a[leaf++];
    }
  }
  // Phase 2: internal node depths from the root down.
  a[n - 2] = 0;
  for (std::ptrdiff_t next = n - 3; next >= 0; --next) a[next] = a[a[next]] + 1;
  // Phase 3: leaf depths from the internal depths.
  std::ptrdiff_t available = 1;
  std::ptrdiff_t used = 0;
  std::uint64_t depth = 0;
  root = n - 2;
  std::ptrdiff_t next = n - 1;
  while (available > 0) {
    while (root >= 0 && a[root] == depth) {
      ++used;
      --root;
    }
    while (available > used) {
      a[next--] = depth;
      --available;
    }
    available = 2 * used;
    ++depth;
    used = 0;
  }
}

}  // namespace

void huffmanCodeLengths(const std::uint32_t* freq, std::size_t count, int limit,
                        std::uint8_t* lengths) {
  std::array<std::uint64_t, kLitCodes> keys;  // frequency << 16 | symbol, then lengths
  std::array<std::uint16_t, kLitCodes> order;
  std::size_t used = 0;
  for (std::size_t s = 0; s < count; ++s) {
    lengths[s] = 0;
    if (freq[s] != 0) keys[used++] = static_cast<std::uint64_t>(freq[s]) << 16U | s;
  }
  if (used == 0) return;
  if (used == 1) {
    lengths[keys[0] & 0xffffU] = 1;
    return;
  }
  // By frequency, ties by symbol: an LSD radix sort on the frequency's bytes is stable and the
  // keys start in symbol order; a plane's frequencies (at most 8192 in a chunk) need two passes.
  std::array<std::uint64_t, kLitCodes> spare;
  std::uint64_t* from = keys.data();
  std::uint64_t* to = spare.data();
  std::uint32_t highest = 0;
  for (std::size_t i = 0; i < count; ++i) highest = std::max(highest, freq[i]);
  for (unsigned shift = 16; shift < 48 && (highest >> (shift - 16)) != 0; shift += 8) {
    std::array<std::uint32_t, 257> start{};
    for (std::size_t i = 0; i < used; ++i) ++start[((from[i] >> shift) & 0xffU) + 1];
    for (std::size_t d = 1; d < start.size(); ++d) start[d] += start[d - 1];
    for (std::size_t i = 0; i < used; ++i) to[start[(from[i] >> shift) & 0xffU]++] = from[i];
    std::swap(from, to);
  }
  if (from != keys.data()) std::copy_n(from, used, keys.data());
  for (std::size_t i = 0; i < used; ++i) {
    order[i] = static_cast<std::uint16_t>(keys[i] & 0xffffU);
    keys[i] >>= 16U;
  }
  inPlaceCodeLengths(keys.data(), static_cast<std::ptrdiff_t>(used));
  // Lengths above the limit become the limit, which oversubscribes the code (the Kraft sum
  // exceeds one); each step then moves a leaf from the limit to just below a shorter leaf,
  // which makes that leaf an internal node: the sum falls by one unit per step.
  std::array<std::size_t, 64> per_length{};
  for (std::size_t i = 0; i < used; ++i)
    ++per_length[std::min<std::uint64_t>(keys[i], static_cast<std::uint64_t>(limit))];
  const auto lim = static_cast<std::size_t>(limit);
  std::uint64_t kraft = 0;
  for (std::size_t len = 1; len <= lim; ++len) kraft += per_length[len] << (lim - len);
  while (kraft > (std::uint64_t{1} << lim)) {
    --per_length[lim];
    for (std::size_t len = lim - 1; len > 0; --len) {
      if (per_length[len] != 0) {
        --per_length[len];
        per_length[len + 1] += 2;
        break;
      }
    }
    --kraft;
  }
  // The least frequent symbols take the longest codes.
  std::size_t i = 0;
  for (std::size_t len = lim; len > 0; --len) {
    for (std::size_t j = 0; j < per_length[len]; ++j)
      lengths[order[i++]] = static_cast<std::uint8_t>(len);
  }
}

/// A little-endian bit stream appended to a byte vector, 32 bits at a time.
class DeflateWriter::BitSink {
 public:
  explicit BitSink(std::vector<std::uint8_t>& out) : out_(out), pos_(out.size()) {}

  /// Room for `bytes` more bytes of output.
  void reserve(std::size_t bytes) {
    if (out_.size() < pos_ + bytes + 8) out_.resize(pos_ + bytes + 8);
  }
  /// Appends the n <= 32 low bits of `bits`; the room must be reserved.
  void put(std::uint64_t bits, unsigned n) {
    acc_ |= bits << count_;
    count_ += n;
    if (count_ >= 32) {
      for (std::size_t b = 0; b < 4; ++b)
        out_[pos_ + b] = static_cast<std::uint8_t>(acc_ >> (8 * b));
      pos_ += 4;
      acc_ >>= 32U;
      count_ -= 32;
    }
  }
  /// Pads to a byte boundary and writes what is pending.
  void align() {
    while (count_ > 0) {
      out_[pos_++] = static_cast<std::uint8_t>(acc_);
      acc_ >>= 8U;
      count_ = count_ > 8 ? count_ - 8 : 0;
    }
    acc_ = 0;
  }
  /// Raw bytes at a byte boundary (after align()).
  void bytes(const std::uint8_t* p, std::size_t n) {
    std::memcpy(out_.data() + pos_, p, n);
    pos_ += n;
  }
  void finish() {
    align();
    out_.resize(pos_);
  }

 private:
  std::vector<std::uint8_t>& out_;
  std::size_t pos_;
  std::uint64_t acc_ = 0;
  unsigned count_ = 0;
};

void DeflateWriter::writePlanes(const std::uint8_t* data, std::size_t planes, std::size_t m,
                                std::vector<std::uint8_t>& out, bool final_block) {
  BitSink sink(out);
  if (planes == 0 && final_block) {
    // A final block with the static code (BTYPE 01) holding only end-of-block (seven zero bits).
    sink.reserve(2);
    sink.put(0b011, 3);
    sink.put(0, 7);
  }
  for (std::size_t b = 0; b < planes; ++b)
    block(data + b * m, m, final_block && b + 1 == planes, sink);
  sink.finish();
}

// Literals, each followed by its run of copies (matches at distance 1) when three or more.
void DeflateWriter::parse(const std::uint8_t* p, std::size_t m) {
  if (symbol_capacity_ < m + 1) {
    symbols_.reset(new Symbol[m + 1]);
    symbol_capacity_ = m + 1;
  }
  lit_freq_.fill(0);
  Symbol* s = symbols_.get();
  std::size_t i = 0;
  while (i < m) {
    const std::uint8_t v = p[i++];
    *s++ = {v, 0};
    ++lit_freq_[v];
    for (;;) {
      const std::size_t limit = std::min(m - i, kMaxMatch);
      std::size_t run = 0;
      while (run < limit && p[i + run] == v) ++run;
      if (run < kMinMatch) break;
      const LengthCode& c = kLengthCodes[run];
      *s++ = {c.symbol, c.extra};
      ++lit_freq_[c.symbol];
      i += run;
    }
  }
  symbol_count_ = static_cast<std::size_t>(s - symbols_.get());
  lit_freq_[kEndOfBlock] = 1;
}

namespace {

// The code lengths of a dynamic block's two codes, run-length coded with 16 (repeat the previous
// 3-6 times), 17 (3-10 zeros) and 18 (11-138 zeros), and the Huffman code of those symbols
// (RFC 1951 3.2.7).
struct CodeLengthCode {
  static constexpr std::array<std::uint8_t, kCodeLengthCodes> kExtraBits = {
      0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 2, 3, 7};

  CodeLengthCode(const std::uint8_t* lengths, std::size_t total) {
    std::array<std::uint32_t, kCodeLengthCodes> freq{};
    const auto emit = [&](std::uint8_t sym, std::size_t extra_value) {
      symbol[count] = sym;
      extra[count++] = static_cast<std::uint8_t>(extra_value);
      ++freq[sym];
    };
    for (std::size_t i = 0; i < total;) {
      const std::uint8_t v = lengths[i];
      std::size_t run = 1;
      while (i + run < total && lengths[i + run] == v) ++run;
      i += run;
      if (v == 0) {
        for (; run >= 11; run -= std::min<std::size_t>(run, 138))
          emit(18, std::min<std::size_t>(run, 138) - 11);
        if (run >= 3) {
          emit(17, run - 3);
          run = 0;
        }
      } else {
        emit(v, 0);
        --run;
        for (; run >= 3; run -= std::min<std::size_t>(run, 6))
          emit(16, std::min<std::size_t>(run, 6) - 3);
      }
      for (; run > 0; --run) emit(v, 0);
    }
    // inflate refuses an incomplete code-length code: give it two symbols at least.
    if (std::count_if(freq.begin(), freq.end(), [](std::uint32_t f) { return f != 0; }) < 2)
      ++freq[freq[0] == 0 ? 0 : 1];
    huffmanCodeLengths(freq.data(), kCodeLengthCodes, kMaxCodeLengthBits, length.data());
    canonicalCodes(length.data(), kCodeLengthCodes, code.data());
    while (hclen > 4 && length[kCodeLengthOrder[hclen - 1]] == 0) --hclen;
  }

  /// Header bits after BFINAL and BTYPE: HLIT, HDIST, HCLEN, the code's lengths, the symbols.
  [[nodiscard]] std::uint64_t bits() const {
    std::uint64_t b = 14 + 3 * hclen;
    for (std::size_t i = 0; i < count; ++i) b += length[symbol[i]] + kExtraBits[symbol[i]];
    return b;
  }

  std::array<std::uint8_t, kLitCodes + 1> symbol{};
  std::array<std::uint8_t, kLitCodes + 1> extra{};
  std::size_t count = 0;
  std::array<std::uint8_t, kCodeLengthCodes> length{};
  std::array<std::uint16_t, kCodeLengthCodes> code{};
  std::size_t hclen = kCodeLengthCodes;
};

}  // namespace

void DeflateWriter::block(const std::uint8_t* p, std::size_t m, bool final_block, BitSink& sink) {
  parse(p, m);
  huffmanCodeLengths(lit_freq_.data(), kLitCodes, kMaxCodeBits, lit_len_.data());
  std::size_t lit_count = 257;  // HLIT + 257: up to the last length symbol used
  for (std::size_t s = 257; s < kLitCodes; ++s) {
    if (lit_freq_[s] != 0) lit_count = s + 1;
  }
  const bool matches = lit_count > 257;
  // One distance code (distance 1, code 0) of one bit when a match uses it, else none.
  std::array<std::uint8_t, kLitCodes + 1> lengths{};
  std::copy_n(lit_len_.begin(), lit_count, lengths.begin());
  lengths[lit_count] = matches ? 1 : 0;
  const CodeLengthCode header(lengths.data(), lit_count + 1);

  // The block's size in bits against storing the plane: a length symbol adds its extra bits and
  // the distance code's one bit.
  std::uint64_t bits = 3 + header.bits();
  for (std::size_t s = 0; s < kLitCodes; ++s)
    bits += static_cast<std::uint64_t>(lit_freq_[s]) * lit_len_[s];
  for (std::size_t s = 257; s < lit_count; ++s)
    bits += static_cast<std::uint64_t>(lit_freq_[s]) * (lengthExtraBits(s) + 1U);
  const std::size_t pieces = std::max<std::size_t>(1, (m + kStoredMax - 1) / kStoredMax);
  if (bits >= 8 * static_cast<std::uint64_t>(m) + pieces * (3 + 7 + 32)) {
    writeStored(p, m, final_block, sink);
    return;
  }

  canonicalCodes(lit_len_.data(), kLitCodes, lit_code_.data());
  sink.reserve(bits / 8 + 1);
  sink.put(final_block ? 1 : 0, 1);
  sink.put(0b10, 2);
  sink.put(lit_count - 257, 5);
  sink.put(0, 5);  // HDIST: one distance code
  sink.put(header.hclen - 4, 4);
  for (std::size_t i = 0; i < header.hclen; ++i) sink.put(header.length[kCodeLengthOrder[i]], 3);
  for (std::size_t i = 0; i < header.count; ++i) {
    const std::uint8_t sym = header.symbol[i];
    const unsigned len = header.length[sym];
    sink.put(header.code[sym] | static_cast<std::uint32_t>(header.extra[i]) << len,
             len + CodeLengthCode::kExtraBits[sym]);
  }
  for (const Symbol& s : std::span(symbols_.get(), symbol_count_)) {
    const unsigned len = lit_len_[s.code];
    if (s.code < kEndOfBlock) {
      sink.put(lit_code_[s.code], len);
    } else {
      // The length code, its extra bits, then distance code 0 (one bit, 0).
      sink.put(lit_code_[s.code] | static_cast<std::uint32_t>(s.extra) << len,
               len + lengthExtraBits(s.code) + 1);
    }
  }
  sink.put(lit_code_[kEndOfBlock], lit_len_[kEndOfBlock]);
}

void DeflateWriter::writeStored(const std::uint8_t* p, std::size_t m, bool final_block,
                                BitSink& sink) {
  const std::size_t pieces = std::max<std::size_t>(1, (m + kStoredMax - 1) / kStoredMax);
  sink.reserve(m + 5 * pieces + 1);
  for (std::size_t offset = 0, piece = 0; piece < pieces; ++piece) {
    const std::size_t len = std::min(kStoredMax, m - offset);
    sink.put(final_block && piece + 1 == pieces ? 1 : 0, 1);
    sink.put(0b00, 2);
    sink.align();
    const auto len16 = static_cast<std::uint16_t>(len);
    sink.put(len16 | static_cast<std::uint32_t>(static_cast<std::uint16_t>(~len16)) << 16U, 32);
    sink.bytes(p + offset, len);
    offset += len;
  }
}

}  // namespace hybridarm::core::codec
