#include "core/control/trajectory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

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
  // Where the fade ends, position, velocity and acceleration are continuous (#20). The
  // smoothstep 3s^2 - 2s^3 once used here left a step of 6 qm sin(phi) / T^2 in the
  // acceleration, 4.2 rad/s^2 in this sweep and 4.6 in the paper's qm = 44 deg one: a jolt that a
  // human's motion does not have, and the largest interaction torque of a transparent session.
  const auto a = evaluateTrajectory(s, 1.0 - 1e-9);
  const auto b = evaluateTrajectory(s, 1.0);
  EXPECT_NEAR(a.q_rad, b.q_rad, 1e-8);
  EXPECT_NEAR(a.qd_rad_s, b.qd_rad_s, 1e-7);
  EXPECT_NEAR(a.qdd_rad_s2, b.qdd_rad_s2, 1e-6);
  // After the fade the motion is the plain sweep.
  TrajectorySpec plain = s;
  plain.fade_in_s = 0.0;
  EXPECT_DOUBLE_EQ(evaluateTrajectory(s, 2.5).q_rad, evaluateTrajectory(plain, 2.5).q_rad);
}

// Without a fade-out the motion stops dead where it ends: the step a fade-out removes.
TEST(Trajectory, WithoutAFadeOutTheSweepStopsDeadAtItsEnd) {
  TrajectorySpec s{TrajectoryKind::kSweep, 4.1, 0.7, 1.0, 6.0, 5.0, 0.0, 0.0, 1.0};
  const auto before = evaluateTrajectory(s, 5.0 - 1e-9);
  const auto after = evaluateTrajectory(s, 5.0);
  EXPECT_GT(std::abs(before.qd_rad_s), 0.5);  // 0.7 * 6 * cos(17.5) = 0.78 rad/s
  EXPECT_EQ(after.qd_rad_s, 0.0);
  EXPECT_TRUE(after.finished);
  EXPECT_NEAR(after.q_rad, before.q_rad, 1e-8);
  EXPECT_DOUBLE_EQ(trajectoryEndS(s), 5.0);
}

// A fade-out continues the motion at its final frequency with the amplitude falling to zero:
// position, velocity and acceleration are continuous where the sweep ends and where the fade-out
// does, and the motion ends at q0 at rest.
TEST(Trajectory, AFadedOutSweepEndsAtTheCentreAtRestWithoutSteps) {
  TrajectorySpec s{TrajectoryKind::kSweep, 4.1, 0.7, 1.0, 6.0, 5.0, 0.0, 0.0, 1.0, 1.0};
  EXPECT_DOUBLE_EQ(trajectoryEndS(s), 6.0);
  for (const double edge : {5.0, 6.0}) {
    const auto a = evaluateTrajectory(s, edge - 1e-9);
    const auto b = evaluateTrajectory(s, edge);
    EXPECT_NEAR(a.q_rad, b.q_rad, 1e-8) << edge;
    EXPECT_NEAR(a.qd_rad_s, b.qd_rad_s, 1e-7) << edge;
    // At the sweep's end the frequency stops rising: a step of qm (dw/dt) cos(phi), here
    // 0.7 * 1 * cos(17.5) = 0.154 rad/s^2.
    EXPECT_NEAR(a.qdd_rad_s2, b.qdd_rad_s2, edge == 5.0 ? 0.16 : 1e-6) << edge;
  }
  const auto end = evaluateTrajectory(s, 6.0);
  EXPECT_TRUE(end.finished);
  EXPECT_DOUBLE_EQ(end.q_rad, 4.1);
  EXPECT_DOUBLE_EQ(end.qd_rad_s, 0.0);
  EXPECT_FALSE(evaluateTrajectory(s, 5.5).finished);
  expectConsistentDerivatives(s, 6.5);
  // The fade-out never moves faster than the sweep's top speed qm w_end ...
  for (double t = 5.0; t < 6.0; t += 1e-4) {
    EXPECT_LE(std::abs(evaluateTrajectory(s, t).qd_rad_s), 0.7 * 6.0 * 1.05) << t;
  }
  // ... and leaves the sweep itself unchanged.
  TrajectorySpec plain = s;
  plain.fade_out_s = 0.0;
  for (double t = 0.0; t < 5.0; t += 0.0137) {
    EXPECT_EQ(evaluateTrajectory(s, t).q_rad, evaluateTrajectory(plain, t).q_rad) << t;
  }
}

TEST(Trajectory, AFadedOutHarmonicEndsAtTheCentreAtRest) {
  // Ten whole periods end at q0 at full speed qm w: the fade-out brings that to rest.
  const double w = 2.0 * std::numbers::pi * 0.25;
  TrajectorySpec s{TrajectoryKind::kHarmonic,         4.1, 0.5, w,   w,
                   10.0 * 2.0 * std::numbers::pi / w, 0.0, 0.0, 4.0, 4.0};
  const double end = s.duration_s;
  EXPECT_NEAR(evaluateTrajectory(s, end - 1e-9).qd_rad_s, 0.5 * w, 1e-6);
  EXPECT_NEAR(evaluateTrajectory(s, end).qd_rad_s, 0.5 * w, 1e-6);
  expectConsistentDerivatives(s, end + 5.0);
  const auto rest = evaluateTrajectory(s, end + 4.0);
  EXPECT_TRUE(rest.finished);
  EXPECT_DOUBLE_EQ(rest.q_rad, 4.1);
  EXPECT_DOUBLE_EQ(trajectoryEndS(s), end + 4.0);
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
