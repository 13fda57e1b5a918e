#include "ui/live_trace_buffer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace hybridarm::ui {
namespace {

core::TelemetrySample sampleAt(std::int64_t t_ns, double q_rad, double qp_nm) {
  core::TelemetrySample s;
  s.loop_time_ns = t_ns;
  s.sensors.joint_count = 1;
  s.sensors.joints[0].q_rad = q_rad;
  s.outputs.joints[0].qp_nm = qp_nm;
  return s;
}

std::vector<core::TelemetrySample> ramp(int n, std::int64_t period_ns) {
  std::vector<core::TelemetrySample> v;
  for (int i = 0; i < n; ++i) v.push_back(sampleAt(i * period_ns, 0.0, static_cast<double>(i)));
  return v;
}

TEST(LiveTraceBuffer, KeepsTheNewestSamplesWhenFull) {
  LiveTraceBuffer b(100);
  const auto v = ramp(250, 1'000'000);
  b.append(v);
  EXPECT_EQ(b.size(), 100U);
  EXPECT_DOUBLE_EQ(b.oldestTime(), 0.150);  // samples 150..249 at 1 ms
  EXPECT_DOUBLE_EQ(b.newestTime(), 0.249);
  EXPECT_EQ(b.appended(), 250U);
}

TEST(LiveTraceBuffer, DecimationKeepsTheExtremesOfEveryColumn) {
  // 1000 samples of Qp = i over 1 s into 10 columns of 0.1 s: column c holds 100c .. 100c+99,
  // so its min is 100c and its max 100c+99, both at the column's centre (c + 0.5) / 10 s.
  LiveTraceBuffer b(2000);
  const auto v = ramp(1000, 1'000'000);
  b.append(v);
  std::vector<PlotPoint> out;
  const auto range = b.decimate(Trace::kQp, 0.0, 1.0, 10, out);
  ASSERT_EQ(out.size(), 20U);
  for (std::size_t c = 0; c < 10; ++c) {
    EXPECT_NEAR(out[2 * c].t_s, (static_cast<double>(c) + 0.5) * 0.1, 1e-12);
    EXPECT_DOUBLE_EQ(out[2 * c].value, 100.0 * static_cast<double>(c));
    EXPECT_DOUBLE_EQ(out[2 * c + 1].value, 100.0 * static_cast<double>(c) + 99.0);
  }
  EXPECT_DOUBLE_EQ(range.lo, 0.0);
  EXPECT_DOUBLE_EQ(range.hi, 999.0);
}

TEST(LiveTraceBuffer, AtMostTwoPointsPerColumnWhateverTheRate) {
  LiveTraceBuffer b(40'000);
  std::vector<core::TelemetrySample> v;
  for (int i = 0; i < 30'000; ++i)
    v.push_back(sampleAt(i * 1'000'000LL, std::sin(i * 0.01), std::cos(i * 0.003)));
  b.append(v);
  std::vector<PlotPoint> out;
  b.decimate(Trace::kAngle, 0.0, 30.0, 1200, out);
  EXPECT_LE(out.size(), 2400U);
  EXPECT_GE(out.size(), 2000U);
}

TEST(LiveTraceBuffer, AngleIsInDegreesAndAnOlderSampleRestarts) {
  LiveTraceBuffer b(10);
  const std::vector<core::TelemetrySample> first{sampleAt(5'000'000, std::acos(-1.0), 0.0)};
  b.append(first);
  std::vector<PlotPoint> out;
  b.decimate(Trace::kAngle, 0.0, 0.01, 1, out);
  ASSERT_EQ(out.size(), 2U);
  EXPECT_NEAR(out[0].value, 180.0, 1e-12);
  const std::vector<core::TelemetrySample> new_session{sampleAt(0, 0.0, 0.0)};
  b.append(new_session);
  EXPECT_EQ(b.size(), 1U);
  EXPECT_DOUBLE_EQ(b.newestTime(), 0.0);
}

TEST(LiveTraceBuffer, QhIsTheTruthWhenTheSimulationKnowsIt) {
  LiveTraceBuffer b(10);
  core::TelemetrySample s = sampleAt(0, 0.0, 0.0);
  s.outputs.joints[0].qh_estimate_nm = 1.0;
  s.sensors.truth[0].interaction_torque_nm = 2.0;
  s.sensors.truth_valid = true;
  core::TelemetrySample t = s;
  t.loop_time_ns = 1'000'000;
  t.sensors.truth_valid = false;
  b.append(std::vector<core::TelemetrySample>{s});
  std::vector<PlotPoint> out;
  b.decimate(Trace::kQh, 0.0, 0.0005, 1, out);
  ASSERT_FALSE(out.empty());
  EXPECT_DOUBLE_EQ(out[0].value, 2.0);
  EXPECT_TRUE(b.truthKnown());
  b.append(std::vector<core::TelemetrySample>{t});
  b.decimate(Trace::kQh, 0.0009, 0.0011, 1, out);
  ASSERT_FALSE(out.empty());
  EXPECT_DOUBLE_EQ(out[0].value, 1.0);
  EXPECT_FALSE(b.truthKnown());
}

}  // namespace
}  // namespace hybridarm::ui
