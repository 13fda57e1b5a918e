#include "core/analysis/reproduction.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include "core/model/units.h"

namespace hybridarm::core {
namespace {

class ReproductionTest : public ::testing::Test {
 protected:
  DeviceProfile profile_ = defaultProfile();
  const JointProfile& j2() const { return profile_.joints.front(); }
  Reproduction rep_ = reproducePaper(profile_.joints.front(), profile_.gravity_m_s2);
};

TEST_F(ReproductionTest, HasTheEightFiguresInOrder) {
  std::vector<std::string> ids;
  for (const auto& f : rep_.figures) ids.push_back(f.id);
  EXPECT_EQ(ids, (std::vector<std::string>{"fig5a", "fig5b", "fig6", "fig7", "fig8", "fig9",
                                           "fig10a", "fig10b"}));
}

TEST_F(ReproductionTest, SampledAt1kHzFrom1To6Seconds) {
  for (const auto& f : rep_.figures) {
    ASSERT_EQ(f.t_s.size(), 5001u) << f.id;
    EXPECT_DOUBLE_EQ(f.t_s.front(), 1.0);
    EXPECT_DOUBLE_EQ(f.t_s.back(), 6.0);
    EXPECT_NEAR(f.t_s[1] - f.t_s[0], 1e-3, 1e-12);
    for (const auto& s : f.series) EXPECT_EQ(s.values.size(), 5001u) << f.id << " " << s.symbol;
  }
}

TEST_F(ReproductionTest, SeriesOfEachFigure) {
  const auto symbols = [&](std::string_view id) {
    std::vector<std::string> out;
    for (const auto& s : rep_.find(id)->series) out.push_back(s.symbol);
    return out;
  };
  const std::vector<std::string> parts{"QJm", "QJl", "Qfr", "Qg"};
  EXPECT_EQ(symbols("fig5a"), parts);
  EXPECT_EQ(symbols("fig5b"), parts);
  EXPECT_EQ(symbols("fig8"), parts);
  EXPECT_EQ(symbols("fig6"), (std::vector<std::string>{"Qr", "Qp", "Qp_alt"}));
  EXPECT_EQ(symbols("fig7"), (std::vector<std::string>{"Qh", "Qh_alt"}));
  EXPECT_EQ(symbols("fig9"), (std::vector<std::string>{"Qr", "Qp", "Qp_alt"}));
  EXPECT_EQ(symbols("fig10a"), (std::vector<std::string>{"Qe", "Qe_alt"}));
  EXPECT_EQ(symbols("fig10b"), (std::vector<std::string>{"Qm", "Qm_alt"}));
}

TEST_F(ReproductionTest, InteractionTorqueAtTheFirstSampleByHand) {
  // t = 1 s, w = 1: q = 55 deg sin(1) + 235 deg = 281.2809 deg, q' = 0.9599311 cos(1) = 0.5186530,
  // q'' = -(q - q0) = -0.8077542.
  // QJm = 1.751e-5 * 400 / 0.89 * -0.8077542 = -0.0063568; QJl = 0.061 * -0.8077542 = -0.0492730
  // Qfr = 0.25 * 0.5186530 + 0.36 = 0.4896632; Qg = 8.65242 * (-0.219 sin q + 0.039 cos q)
  // = 1.9242814 Qr = 2.3583149. xa = 0.0315 (290 deg - q) = 0.0047936, xb = 0.0315 (q - 180 deg) =
  // 0.0556821 Pa = 689.1 * 0.3852064 * 0.1512064 = 40.137103; Pb = 1245 * 0.1003179 * 0.3343179
  // = 41.754905 Qp = 1.617802 * 0.0315 = 0.0509607; Qh = 2.3583149 - 0.0509607 = 2.3073541 N m
  const auto& fig7 = *rep_.find("fig7");
  EXPECT_NEAR(fig7.q_deg.front(), 281.2809042, 1e-6);
  EXPECT_NEAR(fig7.series[0].values.front(), 2.3073541, 1e-6);
  const auto& fig5b = *rep_.find("fig5b");
  EXPECT_NEAR(fig5b.series[0].values.front(), -0.0063568, 1e-7);
  EXPECT_NEAR(fig5b.series[3].values.front(), 1.9242814, 1e-6);
}

TEST_F(ReproductionTest, GearRatio90RaisesMotorInertiaBy20Point25) {
  const auto& a = rep_.find("fig5a")->series[0].values;
  const auto& b = rep_.find("fig5b")->series[0].values;
  for (std::size_t i = 0; i < a.size(); i += 97) EXPECT_NEAR(a[i], b[i] * 20.25, 1e-9);
}

TEST_F(ReproductionTest, NetTorqueIsResistanceMinusPneumatic) {
  const auto& fig6 = *rep_.find("fig6");
  const auto& fig7 = *rep_.find("fig7");
  for (std::size_t i = 0; i < fig6.t_s.size(); ++i) {
    EXPECT_NEAR(fig7.series[0].values[i], fig6.series[0].values[i] - fig6.series[1].values[i],
                1e-12);
  }
}

TEST_F(ReproductionTest, MotorTorqueIsEquation16OfQe) {
  const auto& qe = rep_.find("fig10a")->series[0].values;
  const auto& qm = rep_.find("fig10b")->series[0].values;
  for (std::size_t i = 0; i < qe.size(); i += 13) EXPECT_NEAR(qm[i], qe[i] / 0.89 / 20.0, 1e-12);
}

TEST_F(ReproductionTest, ClaimsAreComputedFromTheSeries) {
  ASSERT_EQ(rep_.claims.size(), 4u);
  for (const auto& c : rep_.claims) {
    const auto* fig = rep_.find(c.figure);
    ASSERT_NE(fig, nullptr);
    const auto it = std::find_if(fig->series.begin(), fig->series.end(),
                                 [&](const Series& s) { return s.symbol == c.series; });
    ASSERT_NE(it, fig->series.end());
    EXPECT_DOUBLE_EQ(c.computed_peak, seriesPeakAbs(*it));
  }
  EXPECT_DOUBLE_EQ(rep_.claims[0].limit, 1.6);
  EXPECT_DOUBLE_EQ(rep_.claims[2].limit, 0.434);
}

TEST_F(ReproductionTest, ClaimFollowsTheProfile) {
  // Not copied from the paper: a profile with a 10x stronger motor makes the motor claim hold.
  DeviceProfile strong = profile_;
  strong.joints.front().params.drive_train.motor_nominal_torque_nm = 4.34;
  const auto rep = reproducePaper(strong.joints.front(), strong.gravity_m_s2);
  EXPECT_TRUE(rep.claims[2].holds());
  // Less friction lowers the interaction peak.
  DeviceProfile smooth = profile_;
  smooth.joints.front().params.drive_train.coulomb_friction_nm = 0.0;
  smooth.joints.front().params.drive_train.viscous_friction_nms = 0.0;
  EXPECT_LT(reproducePaper(smooth.joints.front(), 9.81).claims[0].computed_peak,
            rep_.claims[0].computed_peak);
}

TEST_F(ReproductionTest, AlternativePressurisesBundleB) {
  // At q0 the printed robot run's Qp pulls against gravity; the alternative's pushes with it.
  const auto& fig9 = *rep_.find("fig9");
  const auto mid = std::min_element(fig9.q_deg.begin(), fig9.q_deg.end(),
                                    [](double a, double b) {
                                      return std::abs(a - 235.0) < std::abs(b - 235.0);
                                    }) -
                   fig9.q_deg.begin();
  EXPECT_LT(fig9.series[1].values[static_cast<std::size_t>(mid)], 0.0);
  EXPECT_GT(fig9.series[2].values[static_cast<std::size_t>(mid)], 0.0);
  EXPECT_TRUE(fig9.series[2].alternative);
  EXPECT_FALSE(fig9.series[1].alternative);
}

TEST_F(ReproductionTest, CsvHasTheDocumentedColumnsAndUnits) {
  std::ostringstream out;
  writeFigureCsv(*rep_.find("fig6"), out);
  std::istringstream in(out.str());
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "t [s],q [deg],Qr [N m],Qp [N m],Qp_alt [N m]");
  std::size_t rows = 0;
  std::string line;
  while (std::getline(in, line)) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 4);
  }
  EXPECT_EQ(rows, 5001u);
}

TEST(Reproduction, RejectsANonPositiveRate) {
  const auto p = defaultProfile();
  ReproductionOptions o;
  o.sample_rate_hz = 0.0;
  EXPECT_THROW(reproducePaper(p.joints.front(), 9.81, o), std::invalid_argument);
}

}  // namespace
}  // namespace hybridarm::core
