#pragma once
/// The whole model of one hybrid-actuated joint: resistance torque (9) and its parts (10)-(13),
/// the pneumatic torque (1)-(3), the electric drive's share (15)/(5) and the motor torque (16).
/// Units SI (N m, rad, kg m^2), pressures kPa gauge. Pure functions, real-time safe, no throw.

#include <string>

#include "core/model/drive_train.h"
#include "core/model/joint_geometry.h"
#include "core/model/load.h"
#include "core/model/pneumatic_drive.h"

namespace hybridarm::core {

/// Everything the equations need about one joint, without the load (which changes with the
/// patient) and without g.
struct JointParams {
  std::string name;
  JointGeometry geometry;
  PneumaticDriveParams pneumatics;
  DriveTrainParams drive_train;
};

/// Kinematic state of the joint [rad, rad/s, rad/s^2].
struct JointKinematics {
  double q_rad = 0.0;
  double qd_rad_s = 0.0;
  double qdd_rad_s2 = 0.0;
};

/// The parts of (9), each [N m].
struct ResistanceTorque {
  double motor_inertia_nm = 0.0;  ///< QJm (12)
  double load_inertia_nm = 0.0;   ///< QJl (13)
  double friction_nm = 0.0;       ///< Qfr (11)
  double gravity_nm = 0.0;        ///< Qg (10)
  double total_nm = 0.0;          ///< Qr (9)
};

/// The conditions of one evaluation: what the paper keeps fixed per simulation.
struct EvaluationConditions {
  double gear_ratio = 20.0;  ///< n (the profile's, or a study value such as 90)
  double c = 1.0;            ///< efficiency function C, see efficiencyFunction()
  double gravity_m_s2 = 9.81;
  BundleMounting mounting;  ///< q_min, q_max used in (1), (2)
  double pa_kpa = 0.0;
  double pb_kpa = 0.0;
};

struct JointTorques {
  ResistanceTorque resistance;  ///< Qr and its parts (9)-(13)
  PneumaticTorque pneumatic;    ///< Pa, Pb, Qp (1)-(3)
  double net_nm = 0.0;          ///< Qr - Qp: Qh in (14) when passive, Qe in (15) when active
  double motor_nm = 0.0;        ///< Qm = (Qr - Qp) C / n (16), at the motor axis
};

/// (9) Qr = QJm + QJl + Qfr + Qg
ResistanceTorque resistanceTorque(const JointParams& joint, const LoadParams& load,
                                  const EvaluationConditions& cond, const JointKinematics& k);

/// (9), (1)-(3), (14)/(15) and (16) in one evaluation.
JointTorques evaluateJoint(const JointParams& joint, const LoadParams& load,
                           const EvaluationConditions& cond, const JointKinematics& k);

}  // namespace hybridarm::core
