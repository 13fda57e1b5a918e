// The load's identification (#20) on a motion made from the model itself: the torques that the
// profile's models (1)-(3), (10)-(13), (16) say a known load needs along a known motion. The fit
// must give that load back, and refuse what it cannot identify.
#include "core/analysis/arm_identification.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/model/drive_train.h"
#include "core/model/pneumatic_drive.h"

namespace hybridarm::core {
namespace {

struct TrueLoad {
  double inertia_kgm2 = 0.7;
  double mass_com_x_kgm = 1.5;  // M rho1
  double mass_com_y_kgm = 0.05;
  double viscous_nms = 0.4;
  double coulomb_nm = 0.5;
};

struct Motion {
  std::vector<double> t, q, pa, pb, qm;
};

/// q = q0 + a1 sin(w1 t) + a2 sin(w2 t) at 1 kHz for `seconds`, and the motor torque that, with
/// the bundles at `pa`, `pb`, moves `load` along it.
Motion motionOf(const JointProfile& joint, const TrueLoad& load, double a1, double seconds) {
  const auto& d = joint.params.drive_train;
  const auto& geo = joint.params.geometry;
  const double n = d.gearRatio();
  const double jr_n2 = (d.rotor_inertia_kgm2 + d.gearhead_inertia_kgm2) * n * n;
  Motion m;
  for (int k = 0; k * 1e-3 <= seconds; ++k) {
    const double t = k * 1e-3;
    const double q = 4.1 + a1 * std::sin(2.0 * t) + 0.1 * std::sin(5.0 * t);
    const double qd = 2.0 * a1 * std::cos(2.0 * t) + 0.5 * std::cos(5.0 * t);
    const double qdd = -4.0 * a1 * std::sin(2.0 * t) - 2.5 * std::sin(5.0 * t);
    const double pa = 150.0 + 50.0 * std::sin(t);
    const double pb = 250.0;
    const double qp = pneumaticTorque(joint.params.pneumatics, geo.pulley_radius_m,
                                      {geo.bundle_q_min_rad, geo.bundle_q_max_rad}, pa, pb, q)
                          .torque_nm;
    const double sign = qd > 0.0 ? 1.0 : (qd < 0.0 ? -1.0 : 0.0);
    const double y =
        load.inertia_kgm2 * qdd +
        9.81 * (-load.mass_com_x_kgm * std::sin(q) + load.mass_com_y_kgm * std::cos(q)) +
        load.viscous_nms * qd + load.coulomb_nm * sign;
    // n Qm = C (y - Qp) + Jr n^2 q'', with C by the direction the power then flows.
    double c = efficiencyFunction(PowerFlow::kMotorDrivesLoad, d.gearhead_efficiency);
    double qm = (c * (y - qp) + jr_n2 * qdd) / n;
    if (powerFlowDirection(n * qm, qd) != PowerFlow::kMotorDrivesLoad) {
      c = efficiencyFunction(PowerFlow::kLoadDrivesMotor, d.gearhead_efficiency);
      qm = (c * (y - qp) + jr_n2 * qdd) / n;
    }
    m.t.push_back(t);
    m.q.push_back(q);
    m.pa.push_back(pa);
    m.pb.push_back(pb);
    m.qm.push_back(qm);
  }
  return m;
}

IdentifiedLoad identify(const Motion& m) {
  return identifyLoad(defaultProfile().drivenJoint(), 9.81, {m.t, m.q, m.pa, m.pb, m.qm, {}});
}

TEST(ArmIdentification, GivesBackTheLoadThatMadeTheMotion) {
  const TrueLoad truth;
  const IdentifiedLoad r = identify(motionOf(defaultProfile().drivenJoint(), truth, 0.5, 10.0));
  ASSERT_TRUE(r.accepted()) << r.refusal;
  // The Savitzky-Golay quadratic over 41 ms differentiates sin(5 t) within (5 x 0.02)^2 / 14:
  // below 0.1 %; the rows where |q'| < 0.05 rad/s are left out.
  EXPECT_NEAR(r.inertia_kgm2.value, truth.inertia_kgm2, 0.005 * truth.inertia_kgm2);
  EXPECT_NEAR(r.mass_com_x_kgm.value, truth.mass_com_x_kgm, 0.002 * truth.mass_com_x_kgm);
  EXPECT_NEAR(r.mass_com_y_kgm.value, truth.mass_com_y_kgm, 0.01);
  EXPECT_NEAR(r.viscous_nms.value, truth.viscous_nms, 0.01);
  EXPECT_NEAR(r.coulomb_nm.value, truth.coulomb_nm, 0.01);
  EXPECT_NEAR(r.gravity_moment_nm.value, 9.81 * std::hypot(1.5, 0.05), 0.002 * 14.7);
  EXPECT_NEAR(r.com_angle_rad, std::atan2(0.05, 1.5), 0.005);
  EXPECT_LT(r.relative_residual, 0.01);
  // Each interval holds its truth, and is narrow.
  EXPECT_LE(std::abs(r.mass_com_x_kgm.value - truth.mass_com_x_kgm),
            r.mass_com_x_kgm.ci95 + 0.002 * truth.mass_com_x_kgm);
  EXPECT_LT(r.gravity_moment_nm.ci95, 0.01 * r.gravity_moment_nm.value);
}

TEST(ArmIdentification, TooSmallARangeIsRefusedWithTheRangeItHad) {
  const IdentifiedLoad r = identify(motionOf(defaultProfile().drivenJoint(), {}, 0.02, 10.0));
  EXPECT_FALSE(r.accepted());
  EXPECT_THAT(r.refusal, ::testing::HasSubstr("too small a range of motion"));
  EXPECT_THAT(r.refusal, ::testing::HasSubstr("at least 20.0 deg"));
}

TEST(ArmIdentification, TorquesTheModelCannotExplainAreRefused) {
  Motion m = motionOf(defaultProfile().drivenJoint(), {}, 0.5, 10.0);
  // A patient who pushes on their own, at a rate of their own: 0.25 N m at the motor, 5 N m at
  // the joint through n = 20, against about 13 N m of the load's own.
  for (std::size_t k = 0; k < m.t.size(); ++k) m.qm[k] += 0.25 * std::sin(17.0 * m.t[k]);
  const IdentifiedLoad r = identify(m);
  EXPECT_FALSE(r.accepted());
  EXPECT_THAT(r.refusal, ::testing::HasSubstr("was the patient relaxed"));
}

TEST(ArmIdentification, NoDrivingNoRows) {
  const Motion m = motionOf(defaultProfile().drivenJoint(), {}, 0.5, 2.0);
  const std::vector<double> off(m.t.size(), 0.0);
  const IdentifiedLoad r =
      identifyLoad(defaultProfile().drivenJoint(), 9.81, {m.t, m.q, m.pa, m.pb, m.qm, off});
  EXPECT_EQ(r.rows, 0U);
  EXPECT_THAT(r.refusal, ::testing::HasSubstr("too few samples of motion"));
}

// Samples the loop missed (a late cycle on the wall clock) or the recorder dropped leave gaps in
// the record. A derivative window across a gap would weigh its samples wrongly: those rows are
// left out, the rest identify the load as before. The shifted-time record of a gap whose samples
// are not missing (the angle continuous across it) must not be fitted through it either.
TEST(ArmIdentification, RowsAcrossMissingSamplesAreLeftOutAndTheRestIdentifyTheLoad) {
  const TrueLoad truth;
  const Motion whole = motionOf(defaultProfile().drivenJoint(), truth, 0.5, 10.0);
  Motion m = whole;
  for (std::vector<double>* v : {&m.t, &m.q, &m.pa, &m.pb, &m.qm}) {
    v->erase(v->begin() + 5000, v->begin() + 5050);  // 50 samples lost at 5 s
    v->erase(v->begin() + 2000, v->begin() + 2001);  // and one at 2 s
  }
  const IdentifiedLoad full = identify(whole);
  const IdentifiedLoad r = identify(m);
  ASSERT_TRUE(r.accepted()) << r.refusal;
  EXPECT_LT(r.rows, full.rows);
  // Each gap costs the rows whose 41-sample window holds it (about 4 rows of one per 10).
  EXPECT_GE(r.rows + 12, full.rows - 5);
  EXPECT_NEAR(r.inertia_kgm2.value, truth.inertia_kgm2, 0.005 * truth.inertia_kgm2);
  EXPECT_NEAR(r.mass_com_x_kgm.value, truth.mass_com_x_kgm, 0.002 * truth.mass_com_x_kgm);
  EXPECT_NEAR(r.coulomb_nm.value, truth.coulomb_nm, 0.01);
  EXPECT_LT(r.relative_residual, 0.01);

  Motion shifted = whole;
  for (std::size_t k = 5000; k < shifted.t.size(); ++k) shifted.t[k] += 0.05;
  const IdentifiedLoad s = identify(shifted);
  ASSERT_TRUE(s.accepted()) << s.refusal;
  EXPECT_LT(s.rows, full.rows);
  EXPECT_NEAR(s.inertia_kgm2.value, truth.inertia_kgm2, 0.005 * truth.inertia_kgm2);
}

TEST(ArmIdentification, ChannelsOfDifferentLengthsAreAnError) {
  Motion m = motionOf(defaultProfile().drivenJoint(), {}, 0.5, 1.0);
  m.pa.pop_back();
  EXPECT_THROW((void)identify(m), std::invalid_argument);
}

}  // namespace
}  // namespace hybridarm::core
