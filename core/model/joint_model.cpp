#include "core/model/joint_model.h"

namespace hybridarm::core {

ResistanceTorque resistanceTorque(const JointParams& joint, const LoadParams& load,
                                  const EvaluationConditions& cond, const JointKinematics& k) {
  ResistanceTorque r;
  r.motor_inertia_nm = motorInertiaTorque(joint.drive_train, cond.gear_ratio, cond.c, k.qdd_rad_s2);
  r.load_inertia_nm = loadInertiaTorque(load, k.qdd_rad_s2);
  r.friction_nm = frictionTorque(joint.drive_train, k.qd_rad_s);
  r.gravity_nm = gravityTorque(load, cond.gravity_m_s2, k.q_rad);
  r.total_nm = r.motor_inertia_nm + r.load_inertia_nm + r.friction_nm + r.gravity_nm;  // (9)
  return r;
}

JointTorques evaluateJoint(const JointParams& joint, const LoadParams& load,
                           const EvaluationConditions& cond, const JointKinematics& k) {
  JointTorques t;
  t.resistance = resistanceTorque(joint, load, cond, k);
  t.pneumatic = pneumaticTorque(joint.pneumatics, joint.geometry.pulley_radius_m, cond.mounting,
                                cond.pa_kpa, cond.pb_kpa, k.q_rad);
  t.net_nm = t.resistance.total_nm - t.pneumatic.torque_nm;  // (14) Qh / (15) Qe = Qr - Qp
  t.motor_nm = motorTorqueFromJoint(t.net_nm, cond.c, cond.gear_ratio);  // (16)
  return t;
}

}  // namespace hybridarm::core
