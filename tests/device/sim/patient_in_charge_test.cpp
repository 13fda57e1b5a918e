// Issue 3, validation 1: with the drives passive, the interaction torque the simulation produces
// is the paper's Qh (14) evaluated on the motion the patient actually executes.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <vector>

#include "core/model/joint_model.h"
#include "sim_test_support.h"

namespace hybridarm::device {
namespace {

struct Sample {
  core::JointTruth truth;
  double end_stop_nm = 0.0;
};

class PatientInCharge : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // 4.1: exoskeleton only, drives passive (enable = false), pa = 10 kPa and pb = 0 held by the
    // regulator nodes, the patient imposing (6) from rest at q0.
    SimulatedPlant plant(test::paperProfile());
    plant.setHuman(0, test::activePatient());
    plant.setTarget(0, test::paperPatientInChargeTarget());
    plant.setJointState(0, {core::degToRad(235.0), 0.0, 10.0, 0.0});
    const core::CommandFrame cmd = test::setpointCommand(10.0, 0.0);
    core::SensorFrame frame;
    samples_.clear();
    for (int k = 0; k < 6000; ++k) {
      plant.write(cmd);
      plant.read(frame);
      samples_.push_back({frame.truth[0], plant.lastForces(0).end_stop_nm});
    }
  }

  /// (14) Qh = QJm + QJl + Qfr + Qg - Qp with C = eta (the motor is driven by the patient), n = 20,
  /// the profile's mounting, on the executed q, q', q'' and on the given pressures.
  static double paperQh(const core::JointTruth& t, double pa_kpa, double pb_kpa) {
    const auto& j = test::paperJ2();
    core::EvaluationConditions c;
    c.gear_ratio = j.params.drive_train.gearRatio();
    c.c = j.params.drive_train.gearhead_efficiency;
    c.gravity_m_s2 = test::paperProfile().gravity_m_s2;
    c.mounting = {j.params.geometry.bundle_q_min_rad, j.params.geometry.bundle_q_max_rad};
    c.pa_kpa = pa_kpa;
    c.pb_kpa = pb_kpa;
    return core::evaluateJoint(j.params, j.loads.exoskeleton, c,
                               {t.q_rad, t.qd_rad_s, t.qdd_rad_s2})
        .net_nm;
  }

  /// Samples of the paper's interval t = 1 .. 6 s, away from end-stop contact (k-1 .. k+1 free):
  /// (14) knows no end stops, and the motion (6) spans exactly the range 180 .. 290 deg.
  static bool comparable(std::size_t k) {
    const auto& s = samples_;
    return k >= 999 && k + 1 < s.size() && s[k - 1].end_stop_nm == 0.0 && s[k].end_stop_nm == 0.0 &&
           s[k + 1].end_stop_nm == 0.0;
  }

  static inline std::vector<Sample> samples_;  // t = 1 ms .. 6 s, one per period
};

constexpr double kCoulombBand = 0.005;  // SimConfig default, rad/s

TEST_F(PatientInCharge, SimulatedQhIsEquation14PlusTheDocumentedDifferencesOnly) {
  // The simulation differs from (14) on the true pressures by exactly three terms:
  //  - C: when the motor's inertia gives its energy back (q' q'' < 0) the gearhead passes it with
  //    eta, so the reflected inertia is Jr n^2 eta instead of (14)'s Jr n^2 / eta:
  //    |dQ| <= (1/eta - eta) Jr n^2 |q''| = (1/0.89 - 0.89) * 1.751e-5 * 400 |q''| = 1.639e-3
  //    |q''|;
  //  - friction: Tc tanh(q'/band) instead of Tc sign(q'): |dQ| = Tc |sign(q') - tanh(q'/band)|;
  //  - the end stops' contact torque.
  const auto& dt = test::paperJ2().params.drive_train;
  const double eta = dt.gearhead_efficiency;
  const double jr_n2 =
      (dt.rotor_inertia_kgm2 + dt.gearhead_inertia_kgm2) * dt.gearRatio() * dt.gearRatio();
  const auto& s = samples_;
  for (std::size_t k = 999; k < s.size(); ++k) {
    const auto& t = s[k].truth;
    const double diff = t.interaction_torque_nm - paperQh(t, t.pa_kpa, t.pb_kpa);
    const double sign = t.qd_rad_s > 0.0 ? 1.0 : (t.qd_rad_s < 0.0 ? -1.0 : 0.0);
    const double bound =
        (1.0 / eta - eta) * jr_n2 * std::abs(t.qdd_rad_s2) +
        dt.coulomb_friction_nm * std::abs(sign - std::tanh(t.qd_rad_s / kCoulombBand)) +
        std::abs(s[k].end_stop_nm);
    ASSERT_LE(std::abs(diff), bound + 1e-9) << "t = " << 1e-3 * static_cast<double>(k + 1) << " s";
  }
}

TEST_F(PatientInCharge, QhMatchesEquation14WithinTolerance) {
  // Outside end-stop contact and outside 4 Coulomb bands (|q'| > 0.02 rad/s, where tanh differs
  // from sign by < 7e-4 Tc), the only difference left is C on the reflected inertia, bounded by
  // 1.639e-3 |q''|max. The executed motion reaches |q''| = 162 rad/s^2 (the patient follows (6),
  // whose instantaneous frequency is 2t, not t), so the stated tolerance is 0.28 N m, 2.5 % of the
  // peak |Qh| of 11 N m; the RMS, dominated by the phases where the motor inertia is accelerated
  // (where C = eta holds exactly), must stay below 0.07 N m.
  const auto& s = samples_;
  double max_diff = 0.0;
  double sum_sq = 0.0;
  double peak_qh = 0.0;
  int n = 0;
  int contact = 0;
  for (std::size_t k = 999; k + 1 < s.size(); ++k) {
    if (!comparable(k)) {
      ++contact;
      continue;
    }
    const auto& t = s[k].truth;
    if (std::abs(t.qd_rad_s) <= 4.0 * kCoulombBand) continue;
    const double diff = t.interaction_torque_nm - paperQh(t, t.pa_kpa, t.pb_kpa);
    max_diff = std::max(max_diff, std::abs(diff));
    sum_sq += diff * diff;
    peak_qh = std::max(peak_qh, std::abs(t.interaction_torque_nm));
    ++n;
  }
  const double rms = std::sqrt(sum_sq / n);
  std::cout << "Qh vs (14) on true pressures: max |dQh| = " << max_diff << " N m, rms = " << rms
            << " N m over " << n << " samples; " << contact
            << " samples in end-stop contact; peak |Qh| = " << peak_qh
            << " N m (paper's claim for its (7)-(8) motion: 1.6 N m)\n";
  RecordProperty("max_dqh_nm", std::to_string(max_diff));
  RecordProperty("rms_dqh_nm", std::to_string(rms));
  RecordProperty("peak_qh_nm", std::to_string(peak_qh));
  EXPECT_LE(max_diff, 0.28);
  EXPECT_LE(rms, 0.07);
  EXPECT_LT(contact, 250) << "the comparison must cover at least 95 % of t = 1 .. 6 s";
  EXPECT_GT(n, 4500);
}

TEST_F(PatientInCharge, QhMatchesEquation14AtThePapersConstantPressuresWithinTolerance) {
  // The paper takes pa = 10 kPa, pb = 0 as constant. The regulator nodes hold them only as well as
  // their valves follow the bundles' volume change: at the sweep's end the volume of b changes by
  // up to 5e-5 m^2 * 0.36 m/s ~ 1.8e-5 m^3/s, and venting at a few kPa is slow, so pb rises to
  // ~12 kPa. dQp/dpb <= k_b1 Ln Cmax r = 17.43 * 0.39 * 0.156 * 0.0315 = 0.0334 N m/kPa, i.e.
  // 0.39 N m; with the C term (0.27 N m) the tolerance is 0.7 N m.
  const auto& s = samples_;
  double max_diff = 0.0;
  double max_pb = 0.0;
  for (std::size_t k = 999; k + 1 < s.size(); ++k) {
    const auto& t = s[k].truth;
    if (!comparable(k) || std::abs(t.qd_rad_s) <= 4.0 * kCoulombBand) continue;
    max_diff = std::max(max_diff, std::abs(t.interaction_torque_nm - paperQh(t, 10.0, 0.0)));
    max_pb = std::max(max_pb, t.pb_kpa);
  }
  std::cout << "Qh vs (14) at pa = 10, pb = 0 kPa: max |dQh| = " << max_diff << " N m; pb reached "
            << max_pb << " kPa\n";
  RecordProperty("max_dqh_constant_pressures_nm", std::to_string(max_diff));
  EXPECT_LE(max_diff, 0.7);
}

TEST_F(PatientInCharge, ReportedAccelerationIsTheExecutedOne) {
  // The truth q'' enters (14) above, so it must be the acceleration of the motion actually
  // integrated: central difference of q' over two periods. Its truncation error for a motion at
  // frequency 2t <= 12 rad/s is T^2/6 |q''''| ~ 1e-6 / 6 * 0.96 * 12^4 = 3.3e-3 rad/s^2. The kinks
  // of q'' where C switches (within 0.05 rad/s of q' = 0) are excluded, and so is contact as
  // sampled. Grazing contacts shorter than a period escape that mask; they leave about 0.1 rad/s^2,
  // hence the tolerance 0.3 rad/s^2 (0.2 % of the 162 rad/s^2 reached).
  const auto& s = samples_;
  double max_err = 0.0;
  for (std::size_t k = 999; k + 1 < s.size(); ++k) {
    const auto& t = s[k].truth;
    if (!comparable(k) || std::abs(t.qd_rad_s) < 0.5) continue;
    const double fd = (s[k + 1].truth.qd_rad_s - s[k - 1].truth.qd_rad_s) / 2.0e-3;
    max_err = std::max(max_err, std::abs(fd - t.qdd_rad_s2));
  }
  std::cout << "q'' vs central difference of q': max |error| = " << max_err << " rad/s^2\n";
  EXPECT_LE(max_err, 0.3);
}

TEST_F(PatientInCharge, ThePatientExecutesThePapersMotion) {
  // The active patient tracks (6): at t = 1 .. 6 s the executed angle stays within a few degrees
  // of q0 + qm sin(t^2) and covers the range 180 .. 290 deg.
  const auto target = test::paperPatientInChargeTarget();
  const auto& s = samples_;
  double max_err = 0.0;
  double q_min = 10.0;
  double q_max = 0.0;
  for (std::size_t k = 999; k < s.size(); ++k) {
    const double t_s = 1e-3 * static_cast<double>(k + 1);
    max_err = std::max(max_err, std::abs(s[k].truth.q_rad - target.at(t_s).q_rad));
    q_min = std::min(q_min, s[k].truth.q_rad);
    q_max = std::max(q_max, s[k].truth.q_rad);
  }
  EXPECT_LT(core::radToDeg(max_err), 8.0);
  EXPECT_LT(core::radToDeg(q_min), 181.0);
  EXPECT_GT(core::radToDeg(q_max), 289.0);
}

}  // namespace
}  // namespace hybridarm::device
