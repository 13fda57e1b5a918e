#include "core/control/trajectory.h"

#include <gtest/gtest.h>

#include <cmath>

namespace hybridarm::core {
namespace {

/// The derivatives a trajectory reports must be the derivatives of its position.
void expectConsistentDerivatives(const TrajectorySpec& s, double t_end) {
  constexpr double h = 1e-5;
  for (double t = 0.01; t < t_end - 0.01; t += 0.0371) {
    const auto a = evaluateTrajectory(s, t - h);
    const auto b = evaluateTrajectory(s, t);
    const auto c = evaluateTrajectory(s, t + h);
    EXPECT_NEAR(b.qd_rad_s, (c.q_rad - a.q_rad) / (2 * h), 1e-5) << t;
    EXPECT_NEAR(b.qdd_rad_s2, (c.qd_rad_s - a.qd_rad_s) / (2 * h), 1e-4) << t;
  }
}

TEST(Trajectory, SweepDerivativesAreExact) {
  TrajectorySpec s;
  s.kind = TrajectoryKind::kSweep;
  s.q0_rad = 4.1;
  s.qm_rad = 0.7;
  s.omega_start_rad_s = 1.0;
  s.omega_end_rad_s = 6.0;
  s.duration_s = 5.0;
  expectConsistentDerivatives(s, 5.0);
}

TEST(Trajectory, SweepInstantaneousFrequencyEndsAtOmegaEnd) {
  // The velocity envelope is qm w(t) with w rising 1 -> 6 rad/s: in the last second, where
  // w = 5..6 rad/s, |q'| peaks between 0.7 * 5 = 3.5 and 0.7 * 6 = 4.2 rad/s, and never above
  // the envelope.
  TrajectorySpec s{TrajectoryKind::kSweep, 4.1, 0.7, 1.0, 6.0, 5.0, 0.0, 0.0};
  double peak = 0.0;
  for (double t = 0.0; t < 5.0; t += 1e-4) {
    const double v = std::abs(evaluateTrajectory(s, t).qd_rad_s);
    EXPECT_LE(v, 0.7 * (1.0 + t) + 1e-12);
    if (t >= 4.0) peak = std::max(peak, v);
  }
  EXPECT_GT(peak, 3.5);
  EXPECT_TRUE(evaluateTrajectory(s, 5.5).finished);
}

TEST(Trajectory, FadedSweepStartsAtRestWithExactDerivatives) {
  TrajectorySpec s{TrajectoryKind::kSweep, 4.1, 0.7, 1.0, 6.0, 5.0, 0.0, 0.0, 1.0};
  const auto start = evaluateTrajectory(s, 0.0);
  EXPECT_DOUBLE_EQ(start.q_rad, 4.1);
  EXPECT_DOUBLE_EQ(start.qd_rad_s, 0.0);
  EXPECT_DOUBLE_EQ(start.qdd_rad_s2, 0.0);
  expectConsistentDerivatives(s, 5.0);
  // After the fade the motion is the plain sweep.
  TrajectorySpec plain = s;
  plain.fade_in_s = 0.0;
  EXPECT_DOUBLE_EQ(evaluateTrajectory(s, 2.5).q_rad, evaluateTrajectory(plain, 2.5).q_rad);
}

TEST(Trajectory, HarmonicDerivativesAreExact) {
  TrajectorySpec s{TrajectoryKind::kHarmonic, 4.1, 0.5, 3.0, 3.0, 4.0, 0.0, 0.0};
  expectConsistentDerivatives(s, 4.0);
}

TEST(Trajectory, MinimumJerkStartsAndEndsAtRest) {
  const auto s = minimumJerkMove(3.5, 4.5, 0.5, 0.3);
  EXPECT_NEAR(s.duration_s, 1.875 * 1.0 / 0.5, 1e-12);  // 3.75 s
  const auto a = evaluateTrajectory(s, 0.0);
  EXPECT_DOUBLE_EQ(a.q_rad, 3.5);
  EXPECT_DOUBLE_EQ(a.qd_rad_s, 0.0);
  EXPECT_DOUBLE_EQ(a.qdd_rad_s2, 0.0);
  const auto mid = evaluateTrajectory(s, s.duration_s / 2);
  EXPECT_NEAR(mid.q_rad, 4.0, 1e-12);
  EXPECT_NEAR(mid.qd_rad_s, 0.5, 1e-12);  // the peak speed asked for
  const auto end = evaluateTrajectory(s, s.duration_s + 1.0);
  EXPECT_DOUBLE_EQ(end.q_rad, 4.5);
  EXPECT_TRUE(end.finished);
  expectConsistentDerivatives(s, s.duration_s);
}

TEST(Trajectory, HoldStaysPut) {
  TrajectorySpec s;
  s.q_from_rad = 4.0;
  const auto x = evaluateTrajectory(s, 123.0);
  EXPECT_DOUBLE_EQ(x.q_rad, 4.0);
  EXPECT_DOUBLE_EQ(x.qd_rad_s, 0.0);
}

}  // namespace
}  // namespace hybridarm::core
