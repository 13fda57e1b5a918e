#include "device/sim/sim_config.h"

#include <gtest/gtest.h>

#include <functional>

#include "sim_test_support.h"

namespace hybridarm::device {
namespace {

/// The message of the std::invalid_argument that `f` throws ("" if it does not throw).
std::string thrown(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(SimConfig, DefaultsAreValid) { EXPECT_NO_THROW(validateSimConfig(SimConfig{})); }

TEST(SimConfig, OutOfRangeValueNamesFieldValueAndRange) {
  SimConfig c;
  c.pneumatics.gas.polytropic_index = 1.6;
  const std::string m = thrown([&] { validateSimConfig(c); });
  EXPECT_NE(m.find("SimConfig.pneumatics.gas.polytropic_index"), std::string::npos) << m;
  EXPECT_NE(m.find("1.6"), std::string::npos) << m;
  EXPECT_NE(m.find("[1, 1.4]"), std::string::npos) << m;
}

TEST(SimConfig, RejectsNonFiniteAndInconsistentValues) {
  SimConfig c;
  c.pneumatics.inlet_valve.sonic_conductance_dm3_per_s_bar = std::nan("");
  EXPECT_NE(thrown([&] { validateSimConfig(c); }).find("inlet_valve.sonic_conductance"),
            std::string::npos);
  c = SimConfig{};
  c.integrator.period_s = 1.0e-3 + 1.0e-13;  // not a whole number of ns
  EXPECT_NE(thrown([&] { validateSimConfig(c); }).find("integrator.period_s"), std::string::npos);
  c = SimConfig{};
  c.joint_names = {"J2", "J2"};
  EXPECT_NE(thrown([&] { validateSimConfig(c); }).find("joint_names"), std::string::npos);
}

TEST(SimConfig, UnknownJointIsRejectedByThePlant) {
  SimConfig c;
  c.joint_names = {"J5"};
  const std::string m = thrown([&] { SimulatedPlant p(test::paperProfile(), c); });
  EXPECT_NE(m.find("\"J5\""), std::string::npos) << m;
}

TEST(SimConfig, StiffnessBeyondTheSubstepsStabilityIsRejected) {
  // K = 1e6 N m/rad: sqrt(1e6 / 0.0672) = 3857 rad/s, h = 0.5 ms -> h omega = 1.93 > 1.
  SimConfig c;
  c.end_stop.stiffness_nm_per_rad = 1.0e6;
  const std::string m = thrown([&] { SimulatedPlant p(test::paperProfile(), c); });
  EXPECT_NE(m.find("end_stop.stiffness_nm_per_rad"), std::string::npos) << m;
  // ... and accepted with enough sub-steps.
  c.integrator.substeps = 4;
  EXPECT_NO_THROW(SimulatedPlant(test::paperProfile(), c));
}

TEST(SimConfig, TooStiffPatientIsRejectedAndTheOldOneKept) {
  SimulatedPlant plant(test::paperProfile());
  HumanParams h = test::activePatient();
  h.damping_nms_per_rad = 500.0;  // 500 / 0.0672 * 5e-4 = 3.7 > 1
  EXPECT_THROW(plant.setHuman(0, h), std::invalid_argument);
  EXPECT_EQ(plant.dynamics(0).human().params().mode, HumanMode::kAbsent);
}

TEST(SimConfig, BadJointIndexIsOutOfRange) {
  SimulatedPlant plant(test::paperProfile());
  EXPECT_THROW(plant.setLoad(1, LoadChoice::kExoskeleton), std::out_of_range);
  EXPECT_THROW((void)plant.jointIndex("J1"), std::out_of_range);
  EXPECT_EQ(plant.jointIndex("J2"), 0u);
}

}  // namespace
}  // namespace hybridarm::device
