#pragma once
/// The antagonistic pneumatic drive: bundle forces (1), (2) and the pneumatic torque (3).
/// Units: pressures kPa (gauge), forces N, torque N m, angles rad. Pure, real-time safe, no throw.

#include "core/model/joint_geometry.h"
#include "core/model/pam_bundle.h"

namespace hybridarm::core {

struct PneumaticDriveParams {
  PamBundleParams bundle_a;  ///< bundle "a" (2 muscles), extended at q = q_max
  PamBundleParams bundle_b;  ///< bundle "b" (4 muscles), extended at q = q_min
};

/// The bundles' mounting angles for one evaluation. On the device they come from JointGeometry;
/// the paper's section 4 uses q0 +/- qm of the simulated motion instead.
struct BundleMounting {
  double q_min_rad = 0.0;
  double q_max_rad = 0.0;
};

struct PneumaticTorque {
  double force_a_n = 0.0;  ///< Pa (1) [N]
  double force_b_n = 0.0;  ///< Pb (2) [N]
  double torque_nm = 0.0;  ///< Qp (3) [N m], positive towards increasing q
  BundleValidity validity_a = BundleValidity::kValid;
  BundleValidity validity_b = BundleValidity::kValid;
  [[nodiscard]] bool valid() const {
    return validity_a == BundleValidity::kValid && validity_b == BundleValidity::kValid;
  }
};

/// Contraction of bundle a in (1): x_a = r (q_max - q) [m].
double contractionA(double pulley_radius_m, const BundleMounting& mount, double q_rad);
/// Contraction of bundle b in (2): x_b = r (q - q_min) [m].
double contractionB(double pulley_radius_m, const BundleMounting& mount, double q_rad);

/// (1), (2), (3): Qp = (Pb - Pa) r at joint angle q with bundle pressures pa, pb.
PneumaticTorque pneumaticTorque(const PneumaticDriveParams& drive, double pulley_radius_m,
                                const BundleMounting& mount, double pa_kpa, double pb_kpa,
                                double q_rad);

}  // namespace hybridarm::core
