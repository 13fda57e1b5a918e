#include "core/analysis/sweep.h"

#include <gtest/gtest.h>

#include "core/model/units.h"

namespace hybridarm::core {
namespace {

class SweepTest : public ::testing::Test {
 protected:
  DeviceProfile profile_ = defaultProfile();
  std::vector<SweepRow> run(SweepParam p, double from, double to, int steps,
                            TherapyMode mode = TherapyMode::kPatientInCharge) {
    SweepRequest r;
    r.param = p;
    r.from_si = from;
    r.to_si = to;
    r.steps = steps;
    r.mode = mode;
    return runSweep(profile_.joints.front(), profile_.gravity_m_s2, r);
  }
};

TEST_F(SweepTest, ParameterNames) {
  EXPECT_EQ(parseSweepParam("n"), SweepParam::kGearRatio);
  EXPECT_EQ(parseSweepParam("omega_max"), SweepParam::kOmegaMax);
  EXPECT_EQ(parseSweepParam("gear"), std::nullopt);
  EXPECT_DOUBLE_EQ(sweepParamToSi(SweepParam::kQm, 90.0), degToRad(90.0));
  EXPECT_DOUBLE_EQ(sweepParamToSi(SweepParam::kPa, 90.0), 90.0);
}

TEST_F(SweepTest, ValuesIncludeBothEnds) {
  const auto rows = run(SweepParam::kGearRatio, 10.0, 90.0, 5);
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_DOUBLE_EQ(rows.front().value_si, 10.0);
  EXPECT_DOUBLE_EQ(rows[1].value_si, 30.0);
  EXPECT_DOUBLE_EQ(rows.back().value_si, 90.0);
}

TEST_F(SweepTest, HigherGearRatioRaisesTheInteractionPeak) {
  // (12) grows with n^2: above a few tens the reflected motor inertia dominates.
  const auto rows = run(SweepParam::kGearRatio, 20.0, 90.0, 3);
  EXPECT_LT(rows[0].peak_qh_nm, rows[1].peak_qh_nm);
  EXPECT_LT(rows[1].peak_qh_nm, rows[2].peak_qh_nm);
}

TEST_F(SweepTest, LimitsAreCheckedAgainstTheProfile) {
  const auto rows = run(SweepParam::kPb, 0.0, 300.0, 2, TherapyMode::kRobotInCharge);
  for (const auto& r : rows) {
    EXPECT_EQ(r.motor_nominal_holds, r.peak_qm_nm <= 0.434);
    EXPECT_NEAR(r.peak_gearhead_nm, r.peak_qm_nm * 10.0 * 0.89, 1e-12);
    EXPECT_EQ(r.gearhead_holds, r.peak_gearhead_nm <= 7.0);
    EXPECT_EQ(r.interaction_holds, r.peak_qh_nm <= 1.6);
    EXPECT_DOUBLE_EQ(r.peak_qe_nm, r.peak_qh_nm);
  }
}

TEST_F(SweepTest, InvalidRequestsAreRefusedWithAReason) {
  const auto message = [&](SweepParam p, double from, double to, int steps) {
    try {
      run(p, from, to, steps);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(SweepParam::kPa, 100.0, 50.0, 3).find("--from must not be greater"),
            std::string::npos);
  EXPECT_NE(message(SweepParam::kPa, 0.0, 50.0, 1).find("--steps must be at least 2"),
            std::string::npos);
  EXPECT_NE(message(SweepParam::kPa, 0.0, 900.0, 3).find("pa must lie in [0, 600] kPa"),
            std::string::npos);
  EXPECT_NE(message(SweepParam::kGearRatio, 0.0, 20.0, 3).find("n must lie in"), std::string::npos);
}

}  // namespace
}  // namespace hybridarm::core
