// Issue 3, validation 5: the same seed gives a bit-identical sensor sequence, and plant time
// advances by exactly one period per write(), whatever the wall clock does.

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <vector>

#include "sim_test_support.h"

namespace hybridarm::device {
namespace {

/// Every sensor field as bits, so that equality is bit-identity (and -0.0 != 0.0).
std::vector<std::uint64_t> bits(const core::SensorFrame& f) {
  std::vector<std::uint64_t> out{static_cast<std::uint64_t>(f.timestamp_ns), f.sequence,
                                 f.joint_count};
  for (std::size_t i = 0; i < f.joint_count; ++i) {
    const auto& j = f.joints[i];
    for (const double v :
         {j.q_rad, j.pa_kpa, j.pb_kpa, j.motor_torque_actual_nm, j.motor_velocity_rad_s}) {
      out.push_back(std::bit_cast<std::uint64_t>(v));
    }
    out.push_back(static_cast<std::uint64_t>(j.drive_state));
    const auto& t = f.truth[i];
    for (const double v : {t.q_rad, t.qd_rad_s, t.qdd_rad_s2, t.pa_kpa, t.pb_kpa, t.motor_torque_nm,
                           t.interaction_torque_nm, t.pneumatic_torque_nm}) {
      out.push_back(std::bit_cast<std::uint64_t>(v));
    }
  }
  return out;
}

/// A busy run: patient sweeping with a reaction delay, valves switching, motor enabled.
std::vector<std::vector<std::uint64_t>> record(std::uint64_t seed) {
  SimConfig config;
  config.sensors.seed = seed;
  SimulatedPlant plant(test::paperProfile(), config);
  HumanParams human = test::activePatient();
  human.reaction_delay_s = 0.05;
  plant.setHuman(0, human);
  plant.setTarget(0, test::paperPatientInChargeTarget());
  core::CommandFrame cmd = test::closedCommand();
  cmd.joints[0].enable = true;
  std::vector<std::vector<std::uint64_t>> frames;
  core::SensorFrame f;
  for (int k = 0; k < 2000; ++k) {
    cmd.joints[0].motor_torque_nm = 0.3 * std::sin(0.01 * k);
    cmd.joints[0].bundle_a.inlet_opening = (k / 100) % 2 == 0 ? 1.0 : 0.0;
    cmd.joints[0].bundle_a.exhaust_opening = (k / 100) % 2 == 0 ? 0.0 : 0.5;
    cmd.joints[0].bundle_b.mode = core::BundleCommandMode::kPressureSetpoint;
    cmd.joints[0].bundle_b.pressure_setpoint_kpa = 50.0 + 0.1 * k;
    plant.write(cmd);
    plant.read(f);
    frames.push_back(bits(f));
  }
  return frames;
}

TEST(Determinism, SameSeedGivesBitIdenticalSensorSequence) {
  const auto a = record(42);
  const auto b = record(42);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) ASSERT_EQ(a[k], b[k]) << "frame " << k;
}

TEST(Determinism, OtherSeedChangesOnlyTheNoise) {
  const auto a = record(42);
  const auto b = record(43);
  // Layout of bits(): 3 header words, then q, pa, pb, torque, velocity, state, 8 truth words.
  constexpr std::size_t kPa = 4;
  constexpr std::size_t kPb = 5;
  int differing_pressures = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    for (std::size_t w = 0; w < a[k].size(); ++w) {
      if (w == kPa || w == kPb) {
        differing_pressures += a[k][w] != b[k][w] ? 1 : 0;
      } else {
        ASSERT_EQ(a[k][w], b[k][w]) << "frame " << k << " word " << w;
      }
    }
  }
  EXPECT_GT(differing_pressures, 1000);
}

TEST(Determinism, PlantTimeAdvancesExactlyOnePeriodPerWrite) {
  SimulatedPlant plant(test::paperProfile());
  core::SensorFrame f;
  plant.read(f);
  EXPECT_EQ(f.timestamp_ns, 0);
  EXPECT_EQ(f.sequence, 0u);
  const core::CommandFrame cmd = test::closedCommand();
  for (std::int64_t k = 1; k <= 100000; ++k) {
    plant.write(cmd);
    plant.read(f);
    ASSERT_EQ(f.timestamp_ns, k * 1'000'000) << k;
    ASSERT_EQ(f.sequence, static_cast<std::uint64_t>(k));
  }
  EXPECT_EQ(plant.timeNs(), 100'000'000'000);  // 100 s exactly: ns are counted, not summed
  EXPECT_DOUBLE_EQ(plant.periodSeconds(), 1e-3);
}

TEST(Determinism, ReadDoesNotAdvanceOrResample) {
  SimulatedPlant plant(test::paperProfile());
  plant.write(test::setpointCommand(100.0, 50.0));
  core::SensorFrame first;
  core::SensorFrame second;
  plant.read(first);
  plant.read(second);
  EXPECT_EQ(bits(first), bits(second));
}

TEST(Determinism, OtherPeriodsAreExactToo) {
  SimConfig config;
  config.integrator.period_s = 2.5e-4;
  config.integrator.substeps = 1;
  SimulatedPlant plant(test::paperProfile(), config);
  for (int k = 0; k < 4000; ++k) plant.write(test::closedCommand());
  EXPECT_EQ(plant.timeNs(), 1'000'000'000);
}

}  // namespace
}  // namespace hybridarm::device
