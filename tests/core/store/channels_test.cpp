#include "core/store/channels.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <random>
#include <set>

#include "core/store/store_error.h"
#include "core/store/testing/synthetic_telemetry.h"
#include "tests/core/store/store_test_support.h"

namespace hybridarm::core {
namespace {

namespace fs = std::filesystem;

TEST(Channels, TelemetrySampleHasNotGrownSinceTheTableWasWritten) {
  // A new field in TelemetrySample (core/rt/telemetry_sample.h) must become a channel: add it to
  // core/store/channels.cpp, docs/storage.md and sampleDifference() in store_test_support.h, then
  // update this size. (#5: researchers read every sample, so no field may be left out.)
  // 1096 since #15: the state and fault codes became one-byte enums; 1192 since #16: Qd, the
  // motor position (0x6064) and the device's e-stop contact.
  EXPECT_EQ(sizeof(TelemetrySample), 1192U);
}

TEST(Channels, EveryFieldOfEveryJointRoundTripsThroughItsWord) {
  const std::vector<std::string> joints{"J1", "J2", "J3", "J4"};
  const auto channels = makeSessionChannels(joints);
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 200; ++trial) {
    const TelemetrySample original = testing::randomSample(rng, kMaxJoints);
    TelemetrySample copy{};
    for (const SessionChannel& c : channels) writeWord(copy, c.field, readWord(original, c.field));
    ASSERT_EQ(test::sampleDifference(original, copy), "") << "trial " << trial;
  }
}

TEST(Channels, NamesUnitsAndIndices) {
  const auto channels = makeSessionChannels(std::vector<std::string>{"J2"});
  std::size_t sample_wide = 0;
  std::size_t per_joint = 0;
  for (const ChannelDef& d : channelDefinitions()) (d.per_joint ? per_joint : sample_wide)++;
  ASSERT_EQ(channels.size(), sample_wide + per_joint);
  std::set<std::string> names;
  for (std::size_t i = 0; i < channels.size(); ++i) {
    EXPECT_EQ(channels[i].index, static_cast<int>(i));
    EXPECT_FALSE(channels[i].unit.empty()) << channels[i].name;
    EXPECT_TRUE(names.insert(channels[i].name).second) << "duplicate " << channels[i].name;
  }
  EXPECT_EQ(channels[1].name, std::string(kTimeChannel));
  EXPECT_TRUE(names.count("J2.q") && names.count("J2.truth.Qh") && names.count("J2.Qh_estimate") &&
              names.count("J2.cmd.a.inlet") && names.count("state_code") &&
              names.count("wake_latency"));
  EXPECT_EQ(makeSessionChannels(std::vector<std::string>{}).size(), sample_wide);
}

TEST(Channels, DocsListEveryChannel) {
  std::ifstream in(std::string(HYBRIDARM_SOURCE_DIR) + "/docs/storage.md");
  const std::string docs{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  ASSERT_FALSE(docs.empty());
  for (const ChannelDef& d : channelDefinitions()) {
    const std::string cell = "| `" + std::string(d.per_joint ? "<joint>." : "") +
                             std::string(d.name) + "` | " + std::string(d.unit) + " |";
    EXPECT_NE(docs.find(cell), std::string::npos) << "docs/storage.md lacks the row " << cell;
  }
}

TEST(Channels, RefusesBadJointLists) {
  auto refused = [](std::vector<std::string> joints) {
    try {
      (void)makeSessionChannels(joints);
    } catch (const StoreError& e) {
      return e.kind() == StoreErrorKind::kInvalidArgument;
    }
    return false;
  };
  EXPECT_TRUE(refused({"J1", "J2", "J3", "J4", "J5"}));
  EXPECT_TRUE(refused({"J2", "J2"}));
  EXPECT_TRUE(refused({""}));
  EXPECT_TRUE(refused({"J.2"}));
  EXPECT_TRUE(refused({"J,2"}));
}

TEST(Channels, BindsStoredChannelsByName) {
  auto channels = makeSessionChannels(std::vector<std::string>{"J2", "J3"});
  const auto expected = channels;
  for (auto& c : channels) {
    c.known = false;
    c.field = {};
  }
  channels.push_back({static_cast<int>(channels.size()),
                      "J2.future_channel",
                      "-",
                      ChannelType::kU64,
                      "",
                      false,
                      {}});
  bindKnownChannels(channels, std::vector<std::string>{"J2", "J3"});
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_TRUE(channels[i].known) << channels[i].name;
    EXPECT_EQ(channels[i].field.offset, expected[i].field.offset) << channels[i].name;
    EXPECT_EQ(channels[i].field.size, expected[i].field.size) << channels[i].name;
  }
  EXPECT_FALSE(channels.back().known);
}

}  // namespace
}  // namespace hybridarm::core
