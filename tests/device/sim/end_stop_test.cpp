// Issue 3, validation 4: the end stops hold the joint in its range under the largest torque the
// motor can give. The motor command is saturated to min(peak 0.868, 7 / (10 * 0.89) = 0.78652) N m;
// through n = 20 the gearhead passes at most n Qm / eta = 20 * 0.78652 / 0.89 = 17.675 N m (the
// sim passes n e Qm with e <= 1/eta). Gravity adds at most M g |rho| = 4.354 * 9.81 * 0.28311
// = 12.093 N m (arm), the bundles at 0 kPa less than 2 N m at the range ends.
// Static: penetration <= (17.675 + 12.093 + 2) / 1e5 N m/rad = 3.18e-4 rad = 0.018 deg.
// Dynamic: from the opposite stop the motor accelerates the joint over the whole range (110 deg =
// 1.9199 rad) into the stop. Undamped, the stop absorbs all the work done on the way:
// K d^2 / 2 <= (17.675 + 2) * 1.9199 + 15.90 (gravity, 290 -> 180 deg with the arm) = 53.67 J, so
// d <= sqrt(2 * 53.67 / 1e5) = 0.03276 rad = 1.88 deg; the damper and friction keep it below.

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "sim_test_support.h"

namespace hybridarm::device {
namespace {

struct StopCase {
  const char* name;
  LoadChoice load;
  bool upper;          // drive into range_max (else range_min)
  bool from_far_stop;  // start at the opposite end (dynamic) or at the stop (static)
};

class EndStop : public ::testing::TestWithParam<StopCase> {};

TEST_P(EndStop, HoldsTheJointUnderTheLargestMotorTorque) {
  const StopCase c = GetParam();
  const auto& g = test::paperJ2().params.geometry;
  SimulatedPlant plant(test::paperProfile());
  plant.setLoad(0, c.load);
  const bool start_at_upper = c.upper != c.from_far_stop;
  plant.setJointState(0, {start_at_upper ? g.range_max_rad : g.range_min_rad, 0.0, 0.0, 0.0});
  core::CommandFrame cmd = test::closedCommand();
  cmd.joints[0].enable = true;
  cmd.joints[0].motor_torque_nm = c.upper ? 10.0 : -10.0;  // far beyond the limit: saturates

  core::SensorFrame f;
  double max_depth = 0.0;
  for (int k = 0; k < 3000; ++k) {
    plant.write(cmd);
    plant.read(f);
    const double q = f.truth[0].q_rad;
    const double depth = c.upper ? q - g.range_max_rad : g.range_min_rad - q;
    max_depth = std::max(max_depth, depth);
    // A contact only pushes the joint back into its range, never pulls it out.
    const double stop = plant.lastForces(0).end_stop_nm;
    ASSERT_TRUE(c.upper ? stop <= 0.0 : stop >= 0.0) << "step " << k << ": " << stop;
  }
  const double q = f.truth[0].q_rad;
  const double final_depth = c.upper ? q - g.range_max_rad : g.range_min_rad - q;
  std::cout << c.name << ": peak penetration " << core::radToDeg(max_depth) << " deg, at rest "
            << core::radToDeg(final_depth) << " deg, motor " << f.truth[0].motor_torque_nm
            << " N m\n";
  RecordProperty("peak_penetration_deg", std::to_string(core::radToDeg(max_depth)));
  EXPECT_NEAR(std::abs(f.truth[0].motor_torque_nm), 0.78652, 1e-5);  // the gearhead's limit
  EXPECT_LT(std::abs(f.truth[0].qd_rad_s), 1e-6);                    // at rest against the stop
  EXPECT_GT(final_depth, 0.0);
  EXPECT_LT(final_depth, 3.18e-4);
  EXPECT_LT(max_depth, c.from_far_stop ? 0.03276 : 3.18e-4);
}

INSTANTIATE_TEST_SUITE_P(
    Stops, EndStop,
    ::testing::Values(StopCase{"static_upper_exo", LoadChoice::kExoskeleton, true, false},
                      StopCase{"static_lower_exo", LoadChoice::kExoskeleton, false, false},
                      StopCase{"static_upper_arm", LoadChoice::kExoskeletonWithArm, true, false},
                      StopCase{"static_lower_arm", LoadChoice::kExoskeletonWithArm, false, false},
                      StopCase{"impact_upper_exo", LoadChoice::kExoskeleton, true, true},
                      StopCase{"impact_lower_exo", LoadChoice::kExoskeleton, false, true},
                      StopCase{"impact_upper_arm", LoadChoice::kExoskeletonWithArm, true, true},
                      StopCase{"impact_lower_arm", LoadChoice::kExoskeletonWithArm, false, true}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

}  // namespace
}  // namespace hybridarm::device
