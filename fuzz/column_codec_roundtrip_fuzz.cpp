// Fuzzes the sample column encoder (its zstd-coded byte planes included) with arbitrary columns.
// Invariant: every column decodes bit for bit to what was encoded (the store is lossless).
// Input: byte 0 picks the column's shape — raw 64-bit words, a running sum of small signed steps
// (a smooth signal: prediction, shifts, runs), or doubles that are counts times a step (a
// sensor: the grid) — and the rest gives the words, steps or counts.
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "core/store/sample_codec.h"

using namespace hybridarm::core;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::uint8_t shape = data[0] % 3;
  const std::uint8_t* p = data + 1;
  const std::size_t n = size - 1;
  std::vector<std::uint64_t> words;
  bool doubles = false;
  if (shape == 0) {
    for (std::size_t i = 0; i + 8 <= n; i += 8) {
      std::uint64_t w = 0;
      std::memcpy(&w, p + i, 8);
      words.push_back(w);
    }
    doubles = (data[0] & 4U) != 0;
  } else if (shape == 1) {
    std::uint64_t sum = 0;
    for (std::size_t i = 0; i < n; ++i) {
      sum += static_cast<std::uint64_t>(static_cast<std::int8_t>(p[i]));
      words.push_back(sum << (data[0] >> 3U));
    }
  } else {
    const double step = 2.0 * 3.141592653589793 / 131072.0 * (1 + (data[0] >> 3U));
    for (std::size_t i = 0; i + 2 <= n; i += 2) {
      const auto count = static_cast<std::int16_t>(p[i] | p[i + 1] << 8U);
      words.push_back(std::bit_cast<std::uint64_t>(static_cast<double>(count) * step));
    }
    doubles = true;
  }
  ColumnEncoder encoder;
  ColumnDecoder decoder;
  std::vector<std::uint8_t> blob;
  double grid_step = 0.0;
  encoder.encode(words, blob, doubles, &grid_step);
  std::vector<std::uint64_t> back;
  decoder.decode(blob, words.size(), back);
  if (back != words) __builtin_trap();
  // Again with the grid step the first column found: the hint path must agree too.
  blob.clear();
  encoder.encode(words, blob, doubles, &grid_step);
  decoder.decode(blob, words.size(), back);
  if (back != words) __builtin_trap();
  return 0;
}
