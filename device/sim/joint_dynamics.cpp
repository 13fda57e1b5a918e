#include "device/sim/joint_dynamics.h"

#include <algorithm>
#include <cmath>

#include "core/model/drive_train.h"
#include "core/model/load.h"
#include "core/model/pneumatic_drive.h"

namespace hybridarm::device {
namespace {

constexpr double kKpaPerPa = 1.0e-3;

/// tanh(x), skipping the library call (about 100 instructions) where its double result is exactly
/// +-1, |x| >= 19.1: outside the narrow band around q' = 0, which is most of the time.
double smoothSign(double x) noexcept {
  constexpr double kSaturated = 20.0;
  if (x >= kSaturated) return 1.0;
  if (x <= -kSaturated) return -1.0;
  return std::tanh(x);
}

/// 0 at u = 0, 1 for u >= 1, C1 in between (3u^2 - 2u^3): the blend of C across q' = 0. Its largest
/// slope, 1.5, enters the stiffness estimate.
double smoothStep(double u) noexcept {
  if (u >= 1.0) return 1.0;
  return u * u * (3.0 - 2.0 * u);
}

}  // namespace

JointDynamics::JointDynamics(const core::JointProfile& joint, const SimConfig& config,
                             double gravity_m_s2)
    : joint_(joint),
      load_(joint.loads.exoskeleton),
      mounting_{joint.params.geometry.bundle_q_min_rad, joint.params.geometry.bundle_q_max_rad},
      bundle_a_(joint.params.pneumatics.bundle_a, config.pneumatics),
      bundle_b_(joint.params.pneumatics.bundle_b, config.pneumatics),
      end_stop_(config.end_stop),
      friction_(config.friction),
      n_(joint.params.drive_train.gearRatio()),
      gravity_m_s2_(gravity_m_s2) {
  const auto& d = joint.params.drive_train;
  jr_n_kgm2_ = (d.rotor_inertia_kgm2 + d.gearhead_inertia_kgm2) * n_;
  reflected_inertia_kgm2_ = jr_n_kgm2_ * n_;
  // Evaluated at every integrator stage: the divisions are made once here.
  const double eta = d.gearhead_efficiency;
  e_motor_drives_ = 1.0 / core::efficiencyFunction(core::PowerFlow::kMotorDrivesLoad, eta);
  e_load_drives_ = 1.0 / core::efficiencyFunction(core::PowerFlow::kLoadDrivesMotor, eta);
  e_mid_ = 0.5 * (e_motor_drives_ + e_load_drives_);
  inv_coulomb_band_ = 1.0 / friction_.coulomb_velocity_band_rad_s;
  inv_efficiency_band_ = 1.0 / friction_.efficiency_velocity_band_rad_s;
  human_.configure(HumanParams{}, config.integrator.period_s);
}

void JointDynamics::setLoad(LoadChoice load) noexcept {
  load_choice_ = load;
  load_ = load == LoadChoice::kExoskeleton ? joint_.loads.exoskeleton
                                           : joint_.loads.exoskeleton_with_arm;
}

double JointDynamics::contractionA(double q_rad) const noexcept {
  return core::contractionA(joint_.params.geometry.pulley_radius_m, mounting_, q_rad);
}

double JointDynamics::contractionB(double q_rad) const noexcept {
  return core::contractionB(joint_.params.geometry.pulley_radius_m, mounting_, q_rad);
}

double JointDynamics::endStopTorqueNm(double q, double qd) const noexcept {
  const auto& g = joint_.params.geometry;
  // One-sided Kelvin-Voigt contact. A plain spring-damper would jump to c q' at first touch, and on
  // the rebound its damping would pull the joint back towards the stop: the damping ramps in with
  // penetration, and max(0, .) keeps the contact from pulling.
  if (q > g.range_max_rad) {
    const double depth = q - g.range_max_rad;
    const double c =
        end_stop_.damping_nms_per_rad * std::min(1.0, depth / end_stop_.damping_ramp_rad);
    return -std::max(0.0, end_stop_.stiffness_nm_per_rad * depth + c * qd);
  }
  if (q < g.range_min_rad) {
    const double depth = g.range_min_rad - q;
    const double c =
        end_stop_.damping_nms_per_rad * std::min(1.0, depth / end_stop_.damping_ramp_rad);
    return std::max(0.0, end_stop_.stiffness_nm_per_rad * depth - c * qd);
  }
  return 0.0;
}

JointDerivative JointDynamics::evaluate(const JointState& s, const StageInputs& in,
                                        const BundleDrive& a, const BundleDrive& b,
                                        JointForces* forces) const noexcept {
  const auto& p = joint_.params;
  const auto& dt = p.drive_train;
  const double r = p.geometry.pulley_radius_m;
  const double q = s.q_rad;
  const double qd = locked_ ? 0.0 : s.qd_rad_s;
  const double p_atm = bundle_a_.atmosphericPa();

  const core::PneumaticTorque qp =
      core::pneumaticTorque(p.pneumatics, r, mounting_, (s.pa_abs_pa - p_atm) * kKpaPerPa,
                            (s.pb_abs_pa - p_atm) * kKpaPerPa, q);
  const double qg = core::gravityTorque(load_, gravity_m_s2_, q);
  // (11) with sign(q') replaced by tanh(q'/band): continuous, so the integrator does not chatter
  // around q' = 0; outside a few bands it is (11) to within rounding.
  const double qfr = frictionless_
                         ? 0.0
                         : dt.viscous_friction_nms * qd +
                               dt.coulomb_friction_nm * smoothSign(qd * inv_coulomb_band_);
  const double qstop = endStopTorqueNm(q, qd);
  const double qh = human_.torqueNm(q, qd, in.target) + in.spasm_nm;
  const double f = qp.torque_nm - qg - qfr + qstop + qh;  // everything but the drive train
  const double qm = in.motor_torque_nm;

  // The gearhead passes n e (Qm - Jr n q'') to the joint, e = 1/C: eta when the motor side delivers
  // power, 1/eta when the load drives the motor (C of (12), (16)). The shaft torque's sign does not
  // depend on e: Qm - Jr n q'' = (Qm Jl - Jr n F) / (Jl + e Jr n^2). Across q' = 0 the factor is
  // blended from the mean of eta and 1/eta, so the transmitted torque stays continuous.
  double e = 1.0;
  if (!frictionless_) {
    const double shaft_sign = qm * load_.inertia_kgm2 - jr_n_kgm2_ * f;
    const double e_dir =
        core::powerFlowDirection(shaft_sign, qd) == core::PowerFlow::kMotorDrivesLoad
            ? e_motor_drives_
            : e_load_drives_;
    e = e_mid_ + (e_dir - e_mid_) * smoothStep(std::abs(qd) * inv_efficiency_band_);
  }
  const double qdd =
      locked_ ? 0.0 : (f + n_ * e * qm) / (load_.inertia_kgm2 + e * reflected_inertia_kgm2_);

  JointDerivative out;
  out.q_rate = qd;
  out.qd_rate = qdd;
  out.pa_rate = bundle_a_.pressureRatePaS(s.pa_abs_pa, contractionA(q), -r * qd, a);
  out.pb_rate = bundle_b_.pressureRatePaS(s.pb_abs_pa, contractionB(q), r * qd, b);

  if (forces != nullptr) {
    forces->pneumatic_nm = qp.torque_nm;
    forces->gravity_nm = qg;
    forces->friction_nm = qfr;
    forces->end_stop_nm = qstop;
    forces->human_nm = qh;
    forces->transmission_nm = n_ * e * (qm - jr_n_kgm2_ * qdd);
    forces->motor_nm = qm;
    forces->efficiency_factor = e;
    forces->qdd_rad_s2 = qdd;
  }
  return out;
}

EnergyBreakdown JointDynamics::energy(const JointState& s) const noexcept {
  const auto& g = joint_.params.geometry;
  const double q = s.q_rad;
  const double qd = locked_ ? 0.0 : s.qd_rad_s;
  const double xa = contractionA(q);
  const double xb = contractionB(q);
  EnergyBreakdown e;
  e.kinetic_j = 0.5 * (load_.inertia_kgm2 + reflected_inertia_kgm2_) * qd * qd;
  e.gravity_j = load_.mass_kg * gravity_m_s2_ *
                (load_.com_m.x() * std::cos(q) + load_.com_m.y() * std::sin(q));
  e.muscle_elastic_j = bundle_a_.passiveElasticEnergyJ(xa) + bundle_b_.passiveElasticEnergyJ(xb);
  e.gas_j = bundle_a_.gasEnergyJ(s.pa_abs_pa, xa) + bundle_b_.gasEnergyJ(s.pb_abs_pa, xb);
  const double depth = std::max({0.0, q - g.range_max_rad, g.range_min_rad - q});
  e.end_stop_j = 0.5 * end_stop_.stiffness_nm_per_rad * depth * depth;
  return e;
}

StiffnessEstimate JointDynamics::stiffness(double motor_limit_nm) const noexcept {
  const auto& dt = joint_.params.drive_train;
  const double eta = dt.gearhead_efficiency;
  const double j_min = std::min(joint_.loads.exoskeleton.inertia_kgm2,
                                joint_.loads.exoskeleton_with_arm.inertia_kgm2) +
                       eta * reflected_inertia_kgm2_;
  const auto& h = human_.params();
  StiffnessEstimate k;
  k.end_stop_omega = std::sqrt(end_stop_.stiffness_nm_per_rad / j_min);
  k.end_stop_damping = end_stop_.damping_nms_per_rad / j_min;
  constexpr double kSmoothStepMaxSlope = 1.5;
  k.coulomb_band = dt.coulomb_friction_nm / (friction_.coulomb_velocity_band_rad_s * j_min);
  k.efficiency_band = n_ * motor_limit_nm * (1.0 / eta - eta) / 2.0 * kSmoothStepMaxSlope /
                      (friction_.efficiency_velocity_band_rad_s * j_min);
  k.valve_laminar = std::max(bundle_a_.laminarRatePerS(), bundle_b_.laminarRatePerS());
  k.regulator_loop = std::max(bundle_a_.regulatorRatePerS(), bundle_b_.regulatorRatePerS());
  k.human_damping = (h.damping_nms_per_rad + h.passive_viscosity_nms_per_rad) / j_min;
  return k;
}

}  // namespace hybridarm::device
