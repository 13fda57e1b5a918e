#include "core/store/sample_codec.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <bit>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "core/store/store_error.h"

namespace hybridarm::core {
namespace {

std::vector<std::uint64_t> roundTrip(const std::vector<std::uint64_t>& words,
                                     std::vector<std::uint8_t>* blob_out = nullptr,
                                     bool doubles = false) {
  ColumnEncoder encoder;
  ColumnDecoder decoder;
  std::vector<std::uint8_t> blob;
  encoder.encode(words, blob, doubles);
  std::vector<std::uint64_t> back;
  decoder.decode(blob, words.size(), back);
  if (blob_out != nullptr) *blob_out = blob;
  return back;
}

TEST(SampleCodec, HandComputedSecondDifference) {
  // 5, 7, 9, 11: the second difference with zero history is 5, 7 - 2*5 = -3, then 0, 0; order 3
  // ties with order 2 on the residuals from index 3 on, and the lower order wins. The two head
  // residuals are stored whole; the zero residuals need no plane, no shift and no exception.
  std::vector<std::uint8_t> blob;
  EXPECT_EQ(roundTrip({5, 7, 9, 11}, &blob), (std::vector<std::uint64_t>{5, 7, 9, 11}));
  ASSERT_GE(blob.size(), 24U);
  EXPECT_EQ(blob[0], 0x11);                             // codec 1 (zstd), layout 1 (plain)
  EXPECT_EQ(blob[1], 2);                                // order
  EXPECT_EQ(blob[2], 0);                                // shift
  EXPECT_EQ(blob[3], 0);                                // planes
  EXPECT_EQ(blob[4] | blob[5] | blob[6] | blob[7], 0);  // exceptions
  EXPECT_EQ(blob[8], 5);
  EXPECT_EQ(blob[16], 0xfd);  // -3, two's complement, little-endian
  EXPECT_EQ(blob[23], 0xff);
}

TEST(SampleCodec, ValuesOnABinaryGridLoseTheirCommonTrailingZeros) {
  // Pressures in steps of 0.25 kPa around 250 kPa: successive bit patterns differ by multiples of
  // 2^43 (a step of 0.25 at exponent 2^7 is 2^(52 - 7 - 2) ulps), so the shift takes 43 bits and
  // one plane holds the steps of up to +-127 (zigzag).
  std::vector<std::uint64_t> words;
  for (int i = 0; i < 1000; ++i)
    words.push_back(std::bit_cast<std::uint64_t>(250.0 + 0.25 * (i % 7)));
  std::vector<std::uint8_t> blob;
  EXPECT_EQ(roundTrip(words, &blob), words);
  EXPECT_EQ(blob[1], 1);
  EXPECT_EQ(blob[2], 43);
  EXPECT_EQ(blob[3], 1);
}

TEST(SampleCodec, SensorCountsTimesAScaleAreStoredAsCounts) {
  // An encoder of 2^17 counts per turn: q = k * (2 pi / 2^17) in double arithmetic, k slowly
  // changing. Stored as the counts (format 2) and the step; decoded bit for bit.
  const double lsb = 2.0 * std::numbers::pi / 131072.0;
  std::vector<std::uint64_t> words;
  for (int i = 0; i < 4096; ++i) {
    const auto k = static_cast<std::int64_t>(std::llround(20'000.0 * std::sin(0.002 * i)));
    words.push_back(std::bit_cast<std::uint64_t>(static_cast<double>(k) * lsb));
  }
  std::vector<std::uint8_t> blob;
  EXPECT_EQ(roundTrip(words, &blob, true), words);
  EXPECT_EQ(blob[0], columnFormat(kCodecZstd, kColumnLayoutGrid));
  EXPECT_LT(blob.size(), 4096U / 2);  // under half a byte per value: the counts move by 0 or 1
  // A -0.0 (a small negative reading rounded, in a simulation) has its own count.
  words[100] = std::bit_cast<std::uint64_t>(-0.0);
  EXPECT_EQ(roundTrip(words, &blob, true), words);
  EXPECT_EQ(blob[0], columnFormat(kCodecZstd, kColumnLayoutGrid));
  // One value off the grid by one ulp: stored plainly, still bit for bit.
  words[200] += 1;
  EXPECT_EQ(roundTrip(words, &blob, true), words);
  EXPECT_EQ(blob[0], columnFormat(kCodecZstd, kColumnLayoutPlain));
  // Noise is no grid either.
  std::mt19937_64 rng(1);
  std::normal_distribution<double> noise;
  for (auto& w : words) w = std::bit_cast<std::uint64_t>(noise(rng));
  EXPECT_EQ(roundTrip(words, &blob, true), words);
  EXPECT_EQ(blob[0], columnFormat(kCodecZstd, kColumnLayoutPlain));
}

TEST(SampleCodec, OutliersAreKeptWholeAsExceptions) {
  // A ramp from -2 to +2.1 in steps of 1e-3: in the integer domain of double bit patterns the
  // residuals are small except at the sign change and where the exponent steps (about 11
  // octaves on each side, a residual or two each).
  std::vector<std::uint64_t> words;
  for (int i = 0; i < 4096; ++i) words.push_back(std::bit_cast<std::uint64_t>(1e-3 * (i - 2000.5)));
  std::vector<std::uint8_t> blob;
  EXPECT_EQ(roundTrip(words, &blob), words);
  const std::uint32_t exceptions =
      blob[4] | blob[5] << 8U | blob[6] << 16U | static_cast<std::uint32_t>(blob[7]) << 24U;
  EXPECT_GE(exceptions, 1U);
  EXPECT_LE(exceptions, 64U);
  EXPECT_LT(blob[3], 8);  // far fewer planes than the outlier alone would need
}

TEST(SampleCodec, RoundTripsShortColumns) {
  for (std::size_t n = 0; n <= 6; ++n) {
    std::vector<std::uint64_t> words;
    for (std::size_t i = 0; i < n; ++i) words.push_back(0xfedcba9876543210ULL * (i + 1));
    EXPECT_EQ(roundTrip(words), words) << n;
  }
}

TEST(SampleCodec, RoundTripsEveryBitPattern) {
  std::mt19937_64 rng(7);
  std::vector<std::uint64_t> random(5000);
  for (auto& w : random) w = rng();
  EXPECT_EQ(roundTrip(random), random);

  std::vector<std::uint64_t> extremes;
  for (int i = 0; i < 1000; ++i)
    extremes.push_back(i % 2 == 0 ? 0 : std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(roundTrip(extremes), extremes);

  std::vector<std::uint64_t> specials;
  for (const double d :
       {0.0, -0.0, std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::denorm_min(),
        std::numeric_limits<double>::quiet_NaN()}) {
    for (int i = 0; i < 50; ++i) specials.push_back(std::bit_cast<std::uint64_t>(d));
  }
  specials.push_back(0x7ff0000000000001ULL);  // a signalling NaN with a payload
  specials.push_back(0xfff8dead0000beefULL);  // a negative quiet NaN with a payload
  EXPECT_EQ(roundTrip(specials), specials);
}

TEST(SampleCodec, RoundTripsTheLongestColumnOverSeveralZstdBlocks) {
  // kMaxStoredSamples random words: 8 noise planes of 65 536 bytes, 512 KiB where a zstd block
  // holds 128 KiB.
  std::mt19937_64 rng(11);
  std::vector<std::uint64_t> words(kMaxStoredSamples);
  for (auto& w : words) w = rng();
  EXPECT_EQ(roundTrip(words), words);
}

TEST(SampleCodec, SmoothSignalsCompress) {
  std::vector<std::uint64_t> ramp(4096);
  std::vector<std::uint64_t> sine(4096);
  std::vector<std::uint64_t> constant(4096, std::bit_cast<std::uint64_t>(1.25));
  for (std::size_t i = 0; i < ramp.size(); ++i) {
    ramp[i] = 1'000'000 * i;  // loop_time at 1 kHz
    sine[i] = std::bit_cast<std::uint64_t>(
        std::sin(2.0 * std::numbers::pi * 0.25 * static_cast<double>(i) * 1e-3) + 2.0);
  }
  std::vector<std::uint8_t> blob;
  EXPECT_EQ(roundTrip(ramp, &blob), ramp);
  EXPECT_LT(blob.size(), 40U);
  EXPECT_EQ(roundTrip(constant, &blob), constant);
  EXPECT_LT(blob.size(), 40U);
  EXPECT_EQ(roundTrip(sine, &blob), sine);
  EXPECT_LT(blob.size(), 4096U * 8U / 2U);  // a smooth double costs well under half its 8 bytes
}

// Raw deflate (RFC 1951) of `bytes` by zlib, as the store wrote the planes before #18.
std::vector<std::uint8_t> rawDeflate(const std::vector<std::uint8_t>& bytes) {
  z_stream z{};
  EXPECT_EQ(deflateInit2(&z, 6, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY), Z_OK);
  std::vector<std::uint8_t> out(deflateBound(&z, static_cast<uLong>(bytes.size())));
  z.next_in = const_cast<Bytef*>(bytes.data());  // zlib never writes through it
  z.avail_in = static_cast<uInt>(bytes.size());
  z.next_out = out.data();
  z.avail_out = static_cast<uInt>(out.size());
  EXPECT_EQ(deflate(&z, Z_FINISH), Z_STREAM_END);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

TEST(SampleCodec, DeflateColumnsOfOlderDatabasesStillDecode) {  // #18
  // Codec 0, layout 1, order 0, no shift, one plane, no exceptions: the words 0..99 are their own
  // residuals, zigzag(i) = 2 i, so the one plane is the bytes 0, 2, 4 ... 198.
  std::vector<std::uint8_t> plane;
  std::vector<std::uint64_t> words;
  for (std::uint64_t i = 0; i < 100; ++i) {
    words.push_back(i);
    plane.push_back(static_cast<std::uint8_t>(2 * i));
  }
  std::vector<std::uint8_t> blob{
      columnFormat(kCodecDeflate, kColumnLayoutPlain), 0, 0, 1, 0, 0, 0, 0};
  EXPECT_EQ(blob[0], 1);  // the format byte every database before #18 has
  const auto stream = rawDeflate(plane);
  blob.insert(blob.end(), stream.begin(), stream.end());
  ColumnDecoder decoder;
  std::vector<std::uint64_t> out;
  decoder.decode(blob, words.size(), out);
  EXPECT_EQ(out, words);
}

TEST(SampleCodec, ColumnsWithoutPlaneBytesHaveNoStream) {  // #18
  // A constant column: order 1 leaves the value whole in the head and zero residuals after it,
  // so no plane is needed and the blob is the 8-byte header and the one head word.
  const std::vector<std::uint64_t> constant(1000, 42);
  std::vector<std::uint8_t> blob;
  EXPECT_EQ(roundTrip(constant, &blob), constant);
  EXPECT_EQ(blob[3], 0);  // planes
  EXPECT_EQ(blob.size(), 8U + 8U * blob[1]);
}

TEST(SampleCodec, ACountAboveTheLimitIsRefusedBeforeDecoding) {  // #18
  ColumnEncoder encoder;
  std::vector<std::uint8_t> blob;
  encoder.encode(std::vector<std::uint64_t>(1000, 42), blob);
  ColumnDecoder decoder;
  std::vector<std::uint64_t> out;
  try {
    decoder.decode(blob, std::size_t{1} << 40, out);
    ADD_FAILURE() << "a count of 2^40 was accepted";
  } catch (const StoreError& e) {
    EXPECT_EQ(e.kind(), StoreErrorKind::kCorrupt) << e.what();
  }
  EXPECT_TRUE(out.empty());  // nothing was allocated for it
  const std::vector<std::uint64_t> too_long(kMaxStoredSamples + 1, 1);
  EXPECT_THROW(encoder.encode(too_long, blob), StoreError);
}

TEST(SampleCodec, DamagedBlobsAreRefused) {
  std::mt19937_64 rng(3);
  std::vector<std::uint64_t> words(300);
  for (auto& w : words) w = rng() >> 40U;
  ColumnEncoder encoder;
  std::vector<std::uint8_t> blob;
  encoder.encode(words, blob);
  ColumnDecoder decoder;
  std::vector<std::uint64_t> out;
  auto expect_corrupt = [&](std::vector<std::uint8_t> bad, std::size_t count) {
    try {
      decoder.decode(bad, count, out);
      ADD_FAILURE() << "accepted a damaged blob";
    } catch (const StoreError& e) {
      EXPECT_EQ(e.kind(), StoreErrorKind::kCorrupt) << e.what();
    }
  };
  expect_corrupt({}, 300);
  expect_corrupt(std::vector<std::uint8_t>(
                     blob.begin(), blob.begin() + static_cast<std::ptrdiff_t>(blob.size() / 2)),
                 300);
  expect_corrupt(blob, 299);
  auto wrong_format = blob;
  wrong_format[0] = 9;
  expect_corrupt(wrong_format, 300);
  auto trailing = blob;
  trailing.push_back(0);
  expect_corrupt(trailing, 300);
  auto unknown_codec = blob;
  unknown_codec[0] = columnFormat(2, kColumnLayoutPlain);
  expect_corrupt(unknown_codec, 300);
  auto deflate_header = blob;  // zstd bytes under a deflate format byte
  deflate_header[0] = columnFormat(kCodecDeflate, kColumnLayoutPlain);
  expect_corrupt(deflate_header, 300);
}

}  // namespace
}  // namespace hybridarm::core
