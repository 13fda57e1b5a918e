#pragma once
/// The load carried by the joint: mass, centre of mass and inertia about the joint axis, with its
/// gravity torque (10) and inertia torque (13). Units SI; angle from the Y axis. Pure, no throw.

#include <Eigen/Core>

namespace hybridarm::core {

struct LoadParams {
  double mass_kg = 0.0;                             ///< M
  Eigen::Vector2d com_m = Eigen::Vector2d::Zero();  ///< rho = [rho1; rho2] [m]
  double inertia_kgm2 = 0.0;                        ///< Jl about the joint axis
};

/// (10) Qg = M g (-rho1 sin q + rho2 cos q) [N m]
double gravityTorque(const LoadParams& load, double gravity_m_s2, double q_rad);

/// (13) QJl = Jl q'' [N m]
double loadInertiaTorque(const LoadParams& load, double joint_accel_rad_s2);

}  // namespace hybridarm::core
