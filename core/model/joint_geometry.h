#pragma once
/// Geometry of one hybrid-actuated joint: pulley radius, how the bundles are mounted, and the
/// joint's range. Angles in rad, measured from the Y axis as in the paper (Figure 4).

namespace hybridarm::core {

struct JointGeometry {
  double pulley_radius_m = 0.0;   ///< r, radius of pulley 2 [m]
  double bundle_q_min_rad = 0.0;  ///< q_min in (2): angle at which bundle b is fully extended
  double bundle_q_max_rad = 0.0;  ///< q_max in (1): angle at which bundle a is fully extended
  double range_min_rad = 0.0;     ///< lower end stop [rad]
  double range_max_rad = 0.0;     ///< upper end stop [rad]
};

}  // namespace hybridarm::core
