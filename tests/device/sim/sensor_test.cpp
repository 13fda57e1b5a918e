// Sensor models through the plant: encoder quantisation, pressure noise and resolution.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim_test_support.h"

namespace hybridarm::device {
namespace {

TEST(Sensors, EncoderReadsTheNearestOf2To17Steps) {
  // lsb = 2 pi / 131072 = 4.7937e-5 rad
  const double lsb = 2.0 * std::numbers::pi / 131072.0;
  SimulatedPlant plant(test::paperProfile());
  plant.setGravity(0.0);
  plant.setJointState(0, {core::degToRad(230.0), 0.3, 0.0, 0.0});
  core::SensorFrame f;
  for (int k = 0; k < 200; ++k) {
    plant.write(test::closedCommand());
    plant.read(f);
    const double steps = f.joints[0].q_rad / lsb;
    ASSERT_NEAR(steps, std::round(steps), 1e-6);
    ASSERT_LE(std::abs(f.joints[0].q_rad - f.truth[0].q_rad), 0.5 * lsb + 1e-15);
  }
}

TEST(Sensors, PressureNoiseHasTheConfiguredSpread) {
  // Constant 250 kPa (locked joint, closed valves): readings have sigma^2 = 0.3^2 + 0.25^2 / 12
  // = 0.0952 (noise plus quantisation), sigma = 0.3085 kPa; mean 250. With N = 20000 readings of
  // both bundles the sample sigma is within 2 % and the mean within 0.01 kPa (5 standard errors).
  SimulatedPlant plant(test::paperProfile());
  plant.setJointLocked(0, true);
  plant.setJointState(0, {core::degToRad(235.0), 0.0, 250.0, 250.0});
  core::SensorFrame f;
  double sum = 0.0;
  double sum_sq = 0.0;
  int n = 0;
  for (int k = 0; k < 10000; ++k) {
    plant.write(test::closedCommand());
    plant.read(f);
    for (const double p : {f.joints[0].pa_kpa, f.joints[0].pb_kpa}) {
      ASSERT_NEAR(p / 0.25, std::round(p / 0.25), 1e-9);  // on the 0.25 kPa grid
      sum += p;
      sum_sq += p * p;
      ++n;
    }
  }
  const double mean = sum / n;
  const double sigma = std::sqrt(sum_sq / n - mean * mean);
  EXPECT_NEAR(mean, 250.0, 0.01);
  EXPECT_NEAR(sigma, 0.3085, 0.02 * 0.3085);
}

TEST(Sensors, PressureSensorSaturatesAtItsRange) {
  SimConfig c;
  c.sensors.pressure_range_max_kpa = 500.0;
  c.sensors.pressure_noise_stddev_kpa = 0.0;
  SimulatedPlant plant(test::paperProfile(), c);
  plant.setJointLocked(0, true);
  plant.setJointState(0, {core::degToRad(235.0), 0.0, 580.0, 0.0});
  core::SensorFrame f;
  plant.read(f);
  EXPECT_EQ(f.joints[0].pa_kpa, 500.0);
  EXPECT_NEAR(f.truth[0].pa_kpa, 580.0, 1e-9);
  EXPECT_TRUE(f.truth_valid);
}

}  // namespace
}  // namespace hybridarm::device
