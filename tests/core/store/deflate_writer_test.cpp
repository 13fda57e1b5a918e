#include "core/store/deflate_writer.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>
#include <random>
#include <vector>

namespace hybridarm::core::codec {
namespace {

// Inflates a raw deflate stream with zlib (what ColumnDecoder and Python's zlib do); empty
// on any error, with `ok` false.
std::vector<std::uint8_t> inflateRaw(const std::vector<std::uint8_t>& stream, std::size_t size,
                                     bool& ok) {
  std::vector<std::uint8_t> out(size + 1);
  z_stream s{};
  ok = inflateInit2(&s, -15) == Z_OK;
  s.next_in = const_cast<Bytef*>(stream.data());
  s.avail_in = static_cast<uInt>(stream.size());
  s.next_out = out.data();
  s.avail_out = static_cast<uInt>(out.size());
  const int rc = inflate(&s, Z_FINISH);
  ok = ok && rc == Z_STREAM_END && s.total_out == size && s.avail_in == 0;
  inflateEnd(&s);
  out.resize(size);
  return out;
}

// What zlib's deflate makes of the same planes with the strategy the codec used before
// (level 1, Z_RLE, one block per plane).
std::size_t zlibRleSize(const std::vector<std::uint8_t>& data, std::size_t planes, std::size_t m) {
  z_stream s{};
  deflateInit2(&s, 1, Z_DEFLATED, -15, 6, Z_RLE);
  std::vector<std::uint8_t> out(deflateBound(&s, static_cast<uLong>(data.size())) + 64 * planes);
  s.next_out = out.data();
  s.avail_out = static_cast<uInt>(out.size());
  for (std::size_t b = 0; b < planes; ++b) {
    s.next_in = const_cast<Bytef*>(data.data() + b * m);
    s.avail_in = static_cast<uInt>(m);
    deflate(&s, b + 1 == planes ? Z_FINISH : Z_BLOCK);
  }
  const std::size_t size = s.total_out;
  deflateEnd(&s);
  return size;
}

void expectRoundTrip(const std::vector<std::uint8_t>& data, std::size_t planes, std::size_t m,
                     std::size_t* size = nullptr) {
  DeflateWriter writer;
  std::vector<std::uint8_t> stream = {0xAA};  // appends after what is there
  writer.writePlanes(data.data(), planes, m, stream);
  ASSERT_EQ(stream.front(), 0xAA);
  stream.erase(stream.begin());
  bool ok = false;
  const auto back = inflateRaw(stream, planes * m, ok);
  ASSERT_TRUE(ok) << planes << " planes of " << m << " bytes";
  EXPECT_EQ(back, data);
  if (size != nullptr) *size = stream.size();
}

// Bytes of a geometric distribution: P(v) ~ q^v, the shape of a residual plane.
std::vector<std::uint8_t> geometricBytes(std::size_t n, double q, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::geometric_distribution<int> g(1.0 - q);
  std::vector<std::uint8_t> v(n);
  for (auto& b : v) b = static_cast<std::uint8_t>(std::min(g(rng), 255));
  return v;
}

double kraftSum(const std::vector<std::uint8_t>& lengths) {
  double sum = 0.0;
  for (const std::uint8_t l : lengths) {
    if (l != 0) sum += std::ldexp(1.0, -l);
  }
  return sum;
}

// Cost of an optimal (unlimited) Huffman code, by the textbook merge of the two lightest.
std::uint64_t optimalCost(const std::vector<std::uint32_t>& freq) {
  std::priority_queue<std::uint64_t, std::vector<std::uint64_t>, std::greater<>> q;
  for (const std::uint32_t f : freq) {
    if (f != 0) q.push(f);
  }
  std::uint64_t cost = 0;
  while (q.size() > 1) {
    const std::uint64_t a = q.top();
    q.pop();
    const std::uint64_t b = q.top();
    q.pop();
    cost += a + b;  // every leaf below the new node gets one bit longer
    q.push(a + b);
  }
  return cost;
}

std::uint64_t codeCost(const std::vector<std::uint32_t>& freq,
                       const std::vector<std::uint8_t>& lengths) {
  std::uint64_t cost = 0;
  for (std::size_t s = 0; s < freq.size(); ++s) cost += std::uint64_t{freq[s]} * lengths[s];
  return cost;
}

TEST(HuffmanCodeLengths, HandComputedCode) {
  // Frequencies 1, 1, 2, 4: merge 1+1 = 2, then 2+2 = 4, then 4+4: lengths 3, 3, 2, 1.
  const std::vector<std::uint32_t> freq = {4, 1, 0, 2, 1};
  std::vector<std::uint8_t> lengths(freq.size());
  huffmanCodeLengths(freq.data(), freq.size(), 15, lengths.data());
  EXPECT_EQ(lengths, (std::vector<std::uint8_t>{1, 3, 0, 2, 3}));
}

TEST(HuffmanCodeLengths, OneUsedSymbolGetsOneBit) {
  const std::vector<std::uint32_t> freq = {0, 0, 7, 0};
  std::vector<std::uint8_t> lengths(freq.size(), 9);
  huffmanCodeLengths(freq.data(), freq.size(), 15, lengths.data());
  EXPECT_EQ(lengths, (std::vector<std::uint8_t>{0, 0, 1, 0}));
}

TEST(HuffmanCodeLengths, RandomFrequenciesGiveACompleteOptimalCode) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<std::uint32_t> freq(286);
    for (auto& f : freq) f = rng() % 3 == 0 ? 0U : static_cast<std::uint32_t>(rng() % 1000);
    freq[256] = 1;
    freq[7] = 1;
    // Without a binding limit the code is the optimum itself.
    std::vector<std::uint8_t> free_lengths(freq.size());
    huffmanCodeLengths(freq.data(), freq.size(), 40, free_lengths.data());
    EXPECT_DOUBLE_EQ(kraftSum(free_lengths), 1.0);
    EXPECT_EQ(codeCost(freq, free_lengths), optimalCost(freq)) << "trial " << trial;
    // Deflate's 15 bits bind for the rare symbols (frequency 1 of about 95 000: 16-17 bits):
    // still complete, and within a few bits of the optimum.
    std::vector<std::uint8_t> lengths(freq.size());
    huffmanCodeLengths(freq.data(), freq.size(), 15, lengths.data());
    EXPECT_DOUBLE_EQ(kraftSum(lengths), 1.0);
    EXPECT_LE(*std::max_element(lengths.begin(), lengths.end()), 15);
    EXPECT_GE(codeCost(freq, lengths), optimalCost(freq));
    EXPECT_LE(codeCost(freq, lengths), optimalCost(freq) + 64) << "trial " << trial;
    for (std::size_t s = 0; s < freq.size(); ++s) EXPECT_EQ(lengths[s] == 0, freq[s] == 0);
  }
}

TEST(HuffmanCodeLengths, TheLimitHoldsWhereTheOptimumIsDeeper) {
  // Fibonacci frequencies make the optimal tree a chain: 25 symbols would need 24 bits.
  std::vector<std::uint32_t> freq = {1, 1};
  while (freq.size() < 25) freq.push_back(freq[freq.size() - 1] + freq[freq.size() - 2]);
  for (const int limit : {15, 7}) {
    std::vector<std::uint8_t> lengths(freq.size());
    huffmanCodeLengths(freq.data(), freq.size(), limit, lengths.data());
    EXPECT_LE(*std::max_element(lengths.begin(), lengths.end()), limit);
    EXPECT_DOUBLE_EQ(kraftSum(lengths), 1.0);
    // More frequent symbols never get longer codes.
    for (std::size_t s = 1; s < freq.size(); ++s) EXPECT_LE(lengths[s], lengths[s - 1]);
  }
}

TEST(DeflateWriter, EveryKindOfPlaneInflatesToItself) {
  std::mt19937 rng(11);
  const std::size_t m = 4096;
  std::vector<std::uint8_t> noise(m);
  for (auto& b : noise) b = static_cast<std::uint8_t>(rng());
  std::vector<std::uint8_t> runs;  // runs of 1..600 bytes: matches of every length, and longer
  while (runs.size() < m) {
    const std::size_t len = 1 + rng() % 600;
    const auto v = static_cast<std::uint8_t>(rng() % 3);
    runs.insert(runs.end(), len, v);
  }
  runs.resize(m);
  const std::vector<std::vector<std::uint8_t>> planes = {
      std::vector<std::uint8_t>(m, 0), std::vector<std::uint8_t>(m, 0xff), noise, runs,
      geometricBytes(m, 0.5, 1),       geometricBytes(m, 0.97, 2)};
  for (std::size_t i = 0; i < planes.size(); ++i) {
    SCOPED_TRACE(i);
    expectRoundTrip(planes[i], 1, m);
  }
  // All of them in one stream, one block each, the last one final.
  std::vector<std::uint8_t> all;
  for (const auto& p : planes) all.insert(all.end(), p.begin(), p.end());
  expectRoundTrip(all, planes.size(), m);
}

TEST(DeflateWriter, ShortLongAndEmptyStreams) {
  expectRoundTrip({}, 0, 0);  // no planes: an empty final block
  expectRoundTrip({42}, 1, 1);
  expectRoundTrip({3, 3, 3, 3}, 1, 4);  // a literal and a match of three
  std::mt19937 rng(3);
  std::vector<std::uint8_t> big(150'000);  // stored blocks hold at most 65535 bytes
  for (auto& b : big) b = static_cast<std::uint8_t>(rng());
  expectRoundTrip(big, 1, big.size());
  expectRoundTrip(geometricBytes(150'000, 0.8, 4), 1, 150'000);
}

TEST(DeflateWriter, NoiseIsStoredAndSkewedPlanesCompressAsWellAsZlib) {
  std::mt19937 rng(8);
  const std::size_t m = 4096;
  std::vector<std::uint8_t> noise(m);
  for (auto& b : noise) b = static_cast<std::uint8_t>(rng());
  std::size_t size = 0;
  expectRoundTrip(noise, 1, m, &size);
  EXPECT_LE(size, m + 5);  // a stored block: 5 bytes of header
  for (const double q : {0.3, 0.7, 0.95, 0.995}) {
    const auto plane = geometricBytes(m, q, 9);
    expectRoundTrip(plane, 1, m, &size);
    EXPECT_LE(static_cast<double>(size), 1.02 * static_cast<double>(zlibRleSize(plane, 1, m)))
        << "q = " << q;
  }
}

}  // namespace
}  // namespace hybridarm::core::codec
