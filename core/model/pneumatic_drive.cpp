#include "core/model/pneumatic_drive.h"

namespace hybridarm::core {

double contractionA(double pulley_radius_m, const BundleMounting& mount, double q_rad) {
  return pulley_radius_m * (mount.q_max_rad - q_rad);  // (1): r (q_max - q)
}

double contractionB(double pulley_radius_m, const BundleMounting& mount, double q_rad) {
  return pulley_radius_m * (q_rad - mount.q_min_rad);  // (2): r (q - q_min)
}

PneumaticTorque pneumaticTorque(const PneumaticDriveParams& drive, double pulley_radius_m,
                                const BundleMounting& mount, double pa_kpa, double pb_kpa,
                                double q_rad) {
  const BundleForce a =
      bundleForce(drive.bundle_a, pa_kpa, contractionA(pulley_radius_m, mount, q_rad));
  const BundleForce b =
      bundleForce(drive.bundle_b, pb_kpa, contractionB(pulley_radius_m, mount, q_rad));
  PneumaticTorque out;
  out.force_a_n = a.force_n;
  out.force_b_n = b.force_n;
  out.validity_a = a.validity;
  out.validity_b = b.validity;
  out.torque_nm = (b.force_n - a.force_n) * pulley_radius_m;  // (3) Qp = (Pb - Pa) r
  return out;
}

}  // namespace hybridarm::core
