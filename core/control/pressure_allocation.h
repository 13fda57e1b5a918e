#pragma once
/// Turning a wanted pneumatic torque into bundle pressures: the inverse of (1)-(3) at a given
/// angle, with co-contraction kept as a separate quantity, and gravity balance at a position.
/// Units: kPa gauge, N m, rad. Pure functions: real-time safe, no allocation, no throw.

#include "core/model/load.h"
#include "core/model/pneumatic_drive.h"

namespace hybridarm::core {

struct PressurePair {
  double pa_kpa = 0.0;
  double pb_kpa = 0.0;
  double qp_nm = 0.0;      ///< Qp (3) these pressures give at the angle
  bool saturated = false;  ///< the wanted torque needed more than the maximum pressure
};

/// Qp is affine in the pressures at a fixed angle: Qp = Qp0 + sb pb - sa pa (from (1)-(3)).
struct PneumaticSensitivity {
  double qp0_nm = 0.0;         ///< Qp at pa = pb = 0
  double sa_nm_per_kpa = 0.0;  ///< r k_a1 (Ln - x_a)(Cmax - x_a)
  double sb_nm_per_kpa = 0.0;  ///< r k_b1 (Ln - x_b)(Cmax - x_b)
};

PneumaticSensitivity pneumaticSensitivity(const PneumaticDriveParams& drive, double pulley_radius_m,
                                          const BundleMounting& mount, double q_rad);

/// The pressures that give Qp = wanted at angle q with the less loaded bundle at
/// `cocontraction_kpa` (0: one bundle vented). Each pressure is clamped to [0, its maximum].
PressurePair allocatePressures(const PneumaticDriveParams& drive, double pulley_radius_m,
                               const BundleMounting& mount, double q_rad, double wanted_qp_nm,
                               double cocontraction_kpa);

/// Gravity balance at q0 (the paper: "in another position of the workspace, such compensation can
/// be achieved by other pressures"): the pressures whose Qp equals Qg (10) of the load at q0.
PressurePair balanceGravity(const PneumaticDriveParams& drive, double pulley_radius_m,
                            const BundleMounting& mount, const LoadParams& load,
                            double gravity_m_s2, double q0_rad, double cocontraction_kpa);

/// The pneumatic drive's passive stiffness -dQp/dq at q for fixed pressures [N m/rad].
double pneumaticStiffness(const PneumaticDriveParams& drive, double pulley_radius_m,
                          const BundleMounting& mount, double pa_kpa, double pb_kpa, double q_rad);

}  // namespace hybridarm::core
