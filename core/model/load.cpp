#include "core/model/load.h"

#include <cmath>

namespace hybridarm::core {

double gravityTorque(const LoadParams& load, double gravity_m_s2, double q_rad) {
  // (10) Qg = M g (-rho1 sin q + rho2 cos q)
  return load.mass_kg * gravity_m_s2 *
         (-load.com_m.x() * std::sin(q_rad) + load.com_m.y() * std::cos(q_rad));
}

double loadInertiaTorque(const LoadParams& load, double joint_accel_rad_s2) {
  return load.inertia_kgm2 * joint_accel_rad_s2;  // (13) QJl = Jl q''
}

}  // namespace hybridarm::core
