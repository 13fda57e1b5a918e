#include "core/control/pressure_allocation.h"

#include <algorithm>

namespace hybridarm::core {
namespace {

/// (Ln - x)(Cmax - x) of (1)/(2), zero outside 0 <= x <= Cmax as bundleForce() clamps it.
double shape(const PamBundleParams& b, double x) {
  const double xc = std::clamp(x, 0.0, b.max_contraction_m);
  return (b.rest_length_m - xc) * (b.max_contraction_m - xc);
}

}  // namespace

PneumaticSensitivity pneumaticSensitivity(const PneumaticDriveParams& drive, double pulley_radius_m,
                                          const BundleMounting& mount, double q_rad) {
  const double ga = shape(drive.bundle_a, contractionA(pulley_radius_m, mount, q_rad));
  const double gb = shape(drive.bundle_b, contractionB(pulley_radius_m, mount, q_rad));
  PneumaticSensitivity s;
  s.qp0_nm = pulley_radius_m * (drive.bundle_b.k0_n_per_m2 * gb - drive.bundle_a.k0_n_per_m2 * ga);
  s.sa_nm_per_kpa = pulley_radius_m * drive.bundle_a.k1_n_per_m2_kpa * ga;
  s.sb_nm_per_kpa = pulley_radius_m * drive.bundle_b.k1_n_per_m2_kpa * gb;
  return s;
}

PressurePair allocatePressures(const PneumaticDriveParams& drive, double pulley_radius_m,
                               const BundleMounting& mount, double q_rad, double wanted_qp_nm,
                               double cocontraction_kpa) {
  const auto s = pneumaticSensitivity(drive, pulley_radius_m, mount, q_rad);
  const double c = std::max(0.0, cocontraction_kpa);
  PressurePair p{c, c, 0.0, false};
  // Qp at (c, c); the rest comes from one bundle only: b to raise Qp, a to lower it.
  const double missing = wanted_qp_nm - (s.qp0_nm + (s.sb_nm_per_kpa - s.sa_nm_per_kpa) * c);
  if (missing > 0.0 && s.sb_nm_per_kpa > 0.0) {
    p.pb_kpa = c + missing / s.sb_nm_per_kpa;
  } else if (missing < 0.0 && s.sa_nm_per_kpa > 0.0) {
    p.pa_kpa = c - missing / s.sa_nm_per_kpa;
  }
  const double pa_max = drive.bundle_a.max_pressure_kpa;
  const double pb_max = drive.bundle_b.max_pressure_kpa;
  p.saturated = p.pa_kpa > pa_max || p.pb_kpa > pb_max;
  p.pa_kpa = std::clamp(p.pa_kpa, 0.0, pa_max);
  p.pb_kpa = std::clamp(p.pb_kpa, 0.0, pb_max);
  p.qp_nm = s.qp0_nm + s.sb_nm_per_kpa * p.pb_kpa - s.sa_nm_per_kpa * p.pa_kpa;
  return p;
}

PressurePair balanceGravity(const PneumaticDriveParams& drive, double pulley_radius_m,
                            const BundleMounting& mount, const LoadParams& load,
                            double gravity_m_s2, double q0_rad, double cocontraction_kpa) {
  return allocatePressures(drive, pulley_radius_m, mount, q0_rad,
                           gravityTorque(load, gravity_m_s2, q0_rad), cocontraction_kpa);
}

double pneumaticStiffness(const PneumaticDriveParams& drive, double pulley_radius_m,
                          const BundleMounting& mount, double pa_kpa, double pb_kpa, double q_rad) {
  constexpr double kStep = 1e-5;  // rad; central difference of the quadratic force model
  const double up =
      pneumaticTorque(drive, pulley_radius_m, mount, pa_kpa, pb_kpa, q_rad + kStep).torque_nm;
  const double down =
      pneumaticTorque(drive, pulley_radius_m, mount, pa_kpa, pb_kpa, q_rad - kStep).torque_nm;
  return -(up - down) / (2.0 * kStep);
}

}  // namespace hybridarm::core
