#include "device/can/transport/candump_recorder.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "device/can/transport/candump_log.h"

namespace hybridarm::device::can {
namespace {

std::string tempPath(const char* name) {
  return (std::filesystem::temp_directory_path() /
          (std::string("hybridarm_") + name + "_" + std::to_string(getpid()) + ".log"))
      .string();
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(CandumpRecorder, WritesEveryRecordedFrameAsAParsableLog) {
  const std::string path = tempPath("recorder");
  std::vector<CanFrame> frames;
  {
    CandumpRecorder rec(path, "vcan0",
                        {.ring_capacity = 1024, .drain_period = std::chrono::milliseconds(1)});
    for (std::uint32_t i = 0; i < 500; ++i) {
      CanFrame f;
      f.id = 0x180 + (i % 0x80);
      f.dlc = static_cast<std::uint8_t>(i % 9);
      for (std::size_t b = 0; b < f.dlc; ++b) f.data[b] = static_cast<std::uint8_t>(i + b);
      f.timestamp_ns = 1'700'000'000'000'000'000 + static_cast<std::int64_t>(i) * 1'000'000;
      frames.push_back(f);
      ASSERT_TRUE(rec.record(f));
    }
    rec.stop();
    EXPECT_EQ(rec.written(), 500U);
    EXPECT_EQ(rec.dropped(), 0U);
    EXPECT_TRUE(rec.writeError().empty()) << rec.writeError();
    EXPECT_FALSE(rec.record(frames[0]));  // stopped
  }
  CandumpLogResult log = parseCandumpLog(readFile(path));
  ASSERT_TRUE(log.ok()) << log.error;
  ASSERT_EQ(log.records.size(), frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(log.records[i].frame.id, frames[i].id);
    EXPECT_EQ(log.records[i].frame.data, frames[i].data);
    EXPECT_EQ(log.records[i].frame.timestamp_ns, frames[i].timestamp_ns);
  }
  std::filesystem::remove(path);
}

TEST(CandumpRecorder, AFullRingDropsAndCountsInsteadOfWaiting) {
  const std::string path = tempPath("recorder_full");
  // A writer that drains only once an hour: the 16-slot ring must fill and refuse, not block.
  CandumpRecorder rec(path, "can0", {.ring_capacity = 16, .drain_period = std::chrono::hours(1)});
  // Give the writer no chance to matter: it has drained (nothing) once before we start or not at
  // all; either way no more than 16 + 16 frames can be accepted before the next drain.
  int accepted = 0;
  CanFrame f;
  f.id = 0x100;
  f.timestamp_ns = 1;
  for (int i = 0; i < 100; ++i) accepted += rec.record(f) ? 1 : 0;
  EXPECT_LE(accepted, 32);
  EXPECT_GE(accepted, 16);
  EXPECT_EQ(rec.dropped(), static_cast<std::uint64_t>(100 - accepted));
  std::filesystem::remove(path);
}

TEST(CandumpRecorder, FramesWithoutATimeAreStampedWithTheWallClock) {
  const std::string path = tempPath("recorder_now");
  const auto before = std::chrono::system_clock::now().time_since_epoch();
  {
    CandumpRecorder rec(path, "can0");
    CanFrame f;
    f.id = 0x80;
    ASSERT_TRUE(rec.record(f));
  }
  const auto after = std::chrono::system_clock::now().time_since_epoch();
  CandumpLogResult log = parseCandumpLog(readFile(path));
  ASSERT_TRUE(log.ok()) << log.error;
  ASSERT_EQ(log.records.size(), 1U);
  const auto t = std::chrono::nanoseconds(log.records[0].frame.timestamp_ns);
  EXPECT_GE(t + std::chrono::microseconds(1), before);
  EXPECT_LE(t, after);
  std::filesystem::remove(path);
}

TEST(CandumpRecorder, BadArgumentsAreNamed) {
  try {
    CandumpRecorder rec("/nonexistent-dir/x.log", "can0");
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot create '/nonexistent-dir/x.log'"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(CandumpRecorder(tempPath("bad"), "can0", {.ring_capacity = 100}),
               std::invalid_argument);
  EXPECT_THROW(CandumpRecorder(tempPath("bad"), "has space"), std::invalid_argument);
}

}  // namespace
}  // namespace hybridarm::device::can
