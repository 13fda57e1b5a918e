#include "core/analysis/imposed_motion.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/model/units.h"

namespace hybridarm::core {
namespace {

HarmonicSweep paperPatientMotion() {
  HarmonicSweep m;
  m.q0_rad = degToRad(235.0);
  m.qm_rad = degToRad(55.0);
  return m;
}

TEST(HarmonicSweep, FrequencyRisesUniformlyAsOmegaEqualsT) {
  const auto m = paperPatientMotion();
  for (double t = 1.0; t <= 6.0; t += 0.25) EXPECT_NEAR(m.omega(t), t, 1e-12);
}

TEST(HarmonicSweep, Equations6To8AsPrinted) {
  // t = 2 s: w = 2, q = 55 deg sin(4) + 235 deg = 0.9599311 * -0.7568025 + 4.1015237 = 3.3750455
  // rad (7): 0.9599311 * 2 * cos(4) = 1.9198622 * -0.6536436 = -1.2549057 rad/s (8): -4 *
  // (3.3750455 - 4.1015237) = 2.9059130 rad/s^2
  const auto k = paperPatientMotion().at(2.0);
  EXPECT_NEAR(k.q_rad, 3.3750455, 1e-7);
  EXPECT_NEAR(k.qd_rad_s, -1.2549057, 1e-7);
  EXPECT_NEAR(k.qdd_rad_s2, 2.9059130, 1e-7);
}

TEST(HarmonicSweep, StaysWithinTheAmplitude) {
  const auto m = paperPatientMotion();
  for (double t = 1.0; t <= 6.0; t += 1e-3) {
    const auto k = m.at(t);
    EXPECT_LE(std::abs(k.q_rad - m.q0_rad), m.qm_rad + 1e-12);
    EXPECT_LE(std::abs(k.qd_rad_s), m.qm_rad * m.omega(t) + 1e-12);
  }
}

TEST(HarmonicSweep, PaperMountingIsQ0PlusMinusQm) {
  const auto mount = paperPatientMotion().paperMounting();
  EXPECT_NEAR(radToDeg(mount.q_min_rad), 180.0, 1e-9);
  EXPECT_NEAR(radToDeg(mount.q_max_rad), 290.0, 1e-9);
}

}  // namespace
}  // namespace hybridarm::core
