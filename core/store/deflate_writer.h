#pragma once
/// Raw deflate (RFC 1951) of the column codec's byte planes (sample_codec.h): one block per
/// plane, coded with its own dynamic Huffman code over literals and runs of the previous byte
/// (matches at distance 1: what zlib's Z_RLE strategy finds), or stored when that is smaller.
/// Any inflate reads the result: zlib's, and Python's zlib.decompress(data, -15).
/// Why not zlib's deflate: a chunk has about a hundred such small blocks, and zlib spends most of
/// its time per block on generic machinery (window copies, a symbol tally, three heap-built trees,
/// the static-versus-dynamic choice); this writer knows the block is one plane, and its Huffman
/// codes come from a counting pass and an in-place code-length computation (Moffat-Katajainen).
/// Thread: an object belongs to one thread and keeps its buffers (no allocation once warm, but
/// growth of `out`). No throw but std::bad_alloc.

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace hybridarm::core::codec {

/// Longest code deflate allows for literals/lengths and distances, and for the code-length code.
inline constexpr int kMaxCodeBits = 15;
inline constexpr int kMaxCodeLengthBits = 7;

/// Code lengths of an optimal prefix code over `count` symbols with frequencies `freq`, limited
/// to `limit` bits, into `lengths` (0 for a symbol of frequency 0; a lone used symbol gets 1).
/// Exposed for its tests.
void huffmanCodeLengths(const std::uint32_t* freq, std::size_t count, int limit,
                        std::uint8_t* lengths);

class DeflateWriter {
 public:
  /// Appends to `out` a deflate stream's blocks for `planes` consecutive planes of `m` bytes each
  /// at `data`, the last one final. With `final_block` false the stream goes on after them.
  /// With no planes, an empty final block (when `final_block`). Starts byte-aligned at out's end
  /// and ends padded to a byte.
  void writePlanes(const std::uint8_t* data, std::size_t planes, std::size_t m,
                   std::vector<std::uint8_t>& out, bool final_block = true);

 private:
  struct Symbol {
    std::uint16_t code;   // 0..255 literal, 257..285 length
    std::uint16_t extra;  // a length's extra bits
  };
  class BitSink;

  void block(const std::uint8_t* p, std::size_t m, bool final_block, BitSink& sink);
  static void writeStored(const std::uint8_t* p, std::size_t m, bool final_block, BitSink& sink);
  void parse(const std::uint8_t* p, std::size_t m);

  // The block's symbols; grown, never shrunk nor zeroed (a vector's resize would zero them).
  std::unique_ptr<Symbol[]> symbols_;
  std::size_t symbol_capacity_ = 0;
  std::size_t symbol_count_ = 0;
  std::array<std::uint32_t, 286> lit_freq_{};
  std::array<std::uint8_t, 286> lit_len_{};
  std::array<std::uint16_t, 286> lit_code_{};
};

}  // namespace hybridarm::core::codec
