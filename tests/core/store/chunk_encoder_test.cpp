#include "core/store/chunk_encoder.h"

#include <gtest/gtest.h>

#include <random>

#include "core/store/testing/synthetic_telemetry.h"

namespace hybridarm::core {
namespace {

ChunkBuffer syntheticChunk(std::size_t n, std::uint64_t first) {
  ChunkBuffer buffer(makeSessionChannels(std::vector<std::string>{"J2"}), n);
  const testing::SyntheticTelemetry synth;
  for (std::uint64_t i = 0; i < n; ++i) buffer.append(synth.sample(first + i));
  return buffer;
}

std::vector<std::vector<std::uint8_t>> blobs(const EncodedChunk& chunk) {
  std::vector<std::vector<std::uint8_t>> out;
  for (const auto& c : chunk.columns) out.push_back(c.data);
  return out;
}

TEST(ChunkEncoder, EveryThreadCountWritesTheSameBlobs) {
  const ChunkBuffer a = syntheticChunk(4096, 0);
  const ChunkBuffer b = syntheticChunk(4096, 4096);
  ChunkEncoder one(1);
  EncodedChunk ea;
  EncodedChunk eb;
  one.encode(a, ea);
  one.encode(b, eb);
  for (const std::size_t threads : {2U, 4U}) {
    ChunkEncoder many(threads);
    EXPECT_EQ(many.threads(), threads);
    EncodedChunk ca;
    EncodedChunk cb;
    many.encode(a, ca);
    many.start(b, cb);  // on the helpers, while this thread could fill the next chunk
    many.wait();
    EXPECT_EQ(blobs(ca), blobs(ea)) << threads << " threads";
    EXPECT_EQ(blobs(cb), blobs(eb)) << threads << " threads";
    EXPECT_EQ(cb.first_cycle, 4096U);
    EXPECT_EQ(cb.sample_count, 4096U);
    EXPECT_GT(many.helperCpuTimeNs(), 0);
  }
}

TEST(ChunkEncoder, EncodedColumnsDecodeToTheBuffer) {
  const ChunkBuffer a = syntheticChunk(3000, 77);
  ChunkEncoder encoder(2);
  EncodedChunk chunk;
  encoder.start(a, chunk);
  encoder.wait();
  encoder.wait();  // nothing started: returns at once
  ColumnDecoder decoder;
  std::vector<std::uint64_t> words;
  ASSERT_EQ(chunk.columns.size(), a.channels().size());
  for (std::size_t c = 0; c < chunk.columns.size(); ++c) {
    const int same = sameColumnAs(chunk.columns[c].data);
    ASSERT_LT(same, static_cast<int>(c));  // a reference names an earlier column
    const auto& stored = chunk.columns[same < 0 ? c : static_cast<std::size_t>(same)].data;
    ASSERT_LT(sameColumnAs(stored), 0) << "a chain of references at " << a.channels()[c].name;
    decoder.decode(stored, a.size(), words);
    const auto column = a.column(c);
    EXPECT_TRUE(std::equal(words.begin(), words.end(), column.begin(), column.end()))
        << a.channels()[c].name;
  }
}

// #18: the antagonist valve of bundle b opens as bundle a's exhaust, and the drive is commanded
// the controller's Qm: those columns repeat an earlier one and are stored as 3-byte references.
TEST(ChunkEncoder, AColumnThatRepeatsAnEarlierOneIsAReference) {
  const ChunkBuffer a = syntheticChunk(4096, 0);
  ChunkEncoder encoder(1);
  EncodedChunk chunk;
  encoder.encode(a, chunk);
  const auto& channels = a.channels();
  const auto at = [&](const std::string& name) {
    for (std::size_t c = 0; c < channels.size(); ++c) {
      if (channels[c].name == name) return c;
    }
    throw std::runtime_error("no channel " + name);
  };
  const auto expect_same = [&](const std::string& name, const std::string& as) {
    const auto& blob = chunk.columns[at(name)].data;
    EXPECT_EQ(blob.size(), 3U) << name;
    EXPECT_EQ(sameColumnAs(blob), channels[at(as)].index) << name;
    EXPECT_EQ(chunk.columns[at(name)].vmax, chunk.columns[at(as)].vmax) << name;
  };
  expect_same("J2.cmd.b.inlet", "J2.cmd.a.exhaust");
  expect_same("J2.cmd.b.exhaust", "J2.cmd.a.inlet");
  expect_same("J2.Qm", "J2.cmd.motor_torque");
  EXPECT_LT(sameColumnAs(chunk.columns[at("J2.Qe")].data), 0);  // differs: a blob of its own
  EXPECT_GT(chunk.columns[at("J2.Qe")].data.size(), 3U);
}

TEST(ChunkEncoder, ARangeShorterThanAHelpersWorthIsEncodedHere) {
  const ChunkBuffer a = syntheticChunk(4096, 0);
  ChunkEncoder encoder(2);
  EncodedChunk piece;
  encoder.encode(a, 100, 100 + ChunkEncoder::kMinParallelSamples - 1, piece);
  EXPECT_EQ(encoder.helperCpuTimeNs(), 0);  // no helper woke
  EXPECT_EQ(piece.first_cycle, 100U);
  EXPECT_EQ(piece.sample_count, ChunkEncoder::kMinParallelSamples - 1);
}

}  // namespace
}  // namespace hybridarm::core
