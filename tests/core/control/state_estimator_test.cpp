#include "core/control/state_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <utility>

namespace hybridarm::core {
namespace {

TEST(JointStateEstimator, GainsPlaceATriplePole) {
  // At 25 Hz and 1 kHz: p = exp(-2 pi 0.025) = 0.8546360; k1 = 1 - p^3 = 1 - 0.6242284 = 0.3757716,
  // k2 = 1.5 (1 - p)^2 (1 + p) = 1.5 * 0.0211307 * 1.8546360 = 0.0587846, k3 = (1 - p)^3 =
  // 0.0030716.
  JointStateEstimator e({25.0}, 1e-3);
  EXPECT_NEAR(e.k1(), 0.3757716, 1e-7);
  EXPECT_NEAR(e.k2(), 0.0587846, 1e-7);
  EXPECT_NEAR(e.k3(), 0.0030716, 1e-7);
}

TEST(JointStateEstimator, TracksAParabolaWithoutSteadyStateError) {
  // q = 0.5 + 0.2 t + 1.5 t^2: the constant-acceleration observer converges to it exactly.
  JointStateEstimator e({25.0}, 1e-3);
  e.reset(0.5);
  JointEstimate x;
  double t = 0.0;
  for (int i = 1; i <= 2000; ++i) {
    t = i * 1e-3;
    x = e.update(0.5 + 0.2 * t + 1.5 * t * t);
  }
  EXPECT_NEAR(x.q_rad, 0.5 + 0.2 * t + 1.5 * t * t, 1e-9);
  EXPECT_NEAR(x.qd_rad_s, 0.2 + 3.0 * t, 1e-6);
  EXPECT_NEAR(x.qdd_rad_s2, 3.0, 1e-4);
}

TEST(JointStateEstimator, SinusoidAtTheSweepsTopFrequencyIsFollowedClosely) {
  // 6 rad/s is far below the 157 rad/s observer bandwidth: velocity within 0.5 %.
  JointStateEstimator e({25.0}, 1e-3);
  e.reset(0.0);
  double worst = 0.0;
  for (int i = 1; i <= 5000; ++i) {
    const double t = i * 1e-3;
    const auto& x = e.update(0.7 * std::sin(6.0 * t));
    if (t > 1.0) worst = std::max(worst, std::abs(x.qd_rad_s - 4.2 * std::cos(6.0 * t)));
  }
  EXPECT_LT(worst, 0.005 * 4.2);
}

// RMS velocity and acceleration of the estimate over 19 000 cycles of a 17-bit encoder (2 pi /
// 2^17 = 4.79e-5 rad) at rest on a level boundary: a uniform dither of one count.
std::pair<double, double> ditherNoise(JointStateEstimator& e) {
  const double quantum = 2.0 * M_PI / 131072.0;
  e.reset(0.0);
  double sum_sq_v = 0.0;
  double sum_sq_a = 0.0;
  unsigned state = 12345;
  for (int i = 0; i < 20000; ++i) {
    state = state * 1103515245u + 12345u;
    const auto& x = e.update(((state >> 16) & 1u) ? quantum : 0.0);
    if (i > 1000) {
      sum_sq_v += x.qd_rad_s * x.qd_rad_s;
      sum_sq_a += x.qdd_rad_s2 * x.qdd_rad_s2;
    }
  }
  return {std::sqrt(sum_sq_v / 19000.0), std::sqrt(sum_sq_a / 19000.0)};
}

TEST(JointStateEstimator, EncoderQuantisationNoiseIsSmall) {
  // A 17-bit encoder (2 pi / 2^17 = 4.79e-5 rad) at rest on a level boundary: a uniform dither
  // of one count. The acceleration noise must stay far below what would matter in (13):
  // 0.594 kg m^2 * 1 rad/s^2 = 0.6 N m.
  JointStateEstimator e({25.0}, 1e-3);
  const auto [v_rms, a_rms] = ditherNoise(e);
  EXPECT_LT(v_rms, 0.01);
  EXPECT_LT(a_rms, 1.0);
}

TEST(JointStateEstimator, QuantisationNoiseAtTheDefaultBandwidthIsBounded) {
  // The default 100 Hz passes far more of the encoder's noise than 25 Hz (acceleration noise
  // grows with w_o^2.5 for white position noise). Worst case, a one-count dither at rest: the
  // velocity noise must stay below 0.02 rad/s and the acceleration noise below 4 rad/s^2 RMS,
  // i.e. below 0.067 kg m^2 * 4 = 0.27 N m through (12)+(13) with the exoskeleton alone
  // (patient in charge). Measured 0.014 rad/s and 3.0 rad/s^2 (docs/control.md).
  const EstimatorParams defaults;
  ASSERT_EQ(defaults.bandwidth_hz, 100.0);
  JointStateEstimator e(defaults, 1e-3);
  const auto [v_rms, a_rms] = ditherNoise(e);
  EXPECT_LT(v_rms, 0.02);
  EXPECT_LT(a_rms, 4.0);
  EXPECT_GT(a_rms, 1.0);  // and it is not the 25 Hz figure: the trade-off is real
}

TEST(JointStateEstimator, RejectsBadParameters) {
  EXPECT_THROW(JointStateEstimator({0.0}, 1e-3), std::invalid_argument);
  EXPECT_THROW(JointStateEstimator({600.0}, 1e-3), std::invalid_argument);
  EXPECT_THROW(JointStateEstimator({25.0}, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace hybridarm::core
