#pragma once
/// Forward dynamics of one hybrid-actuated joint with the patient's arm: the rigid load with
/// gravity (10) and friction (11) regularised at q' = 0, the motor and gearhead inertia reflected
/// through n with the efficiency function C of (12)/(16) applied by power-flow direction, the
/// bundles' torque (1)-(3) on the simulated pressures, the end stops and the human torque Qh.
///   (Jl + e Jr n^2) q'' = Qp - Qg - Qfr + Qstop + Qh + n e Qm,   e = 1/C,  Jr = Jm + Jtr
/// State: q [rad], q' [rad/s], pa, pb [Pa absolute]. Setters are not real-time; evaluate() and
/// energy() are real-time safe, noexcept and allocation-free. The constructor throws
/// std::invalid_argument (from the bundles' volume model).

#include "core/profile/device_profile.h"
#include "device/sim/human_model.h"
#include "device/sim/pneumatic_bundle_sim.h"
#include "device/sim/sim_config.h"

namespace hybridarm::device {

/// Which of the profile's loads the joint carries (paper section 4).
enum class LoadChoice {
  kExoskeleton,         ///< 4.1: the exoskeleton alone (Me, rho, Je)
  kExoskeletonWithArm,  ///< 4.2: exoskeleton + the arm of a 70 kg person
};

struct JointState {
  double q_rad = 0.0;
  double qd_rad_s = 0.0;
  double pa_abs_pa = 0.0;
  double pb_abs_pa = 0.0;
};

/// d/dt of JointState.
struct JointDerivative {
  double q_rate = 0.0;   ///< q' [rad/s]
  double qd_rate = 0.0;  ///< q'' [rad/s^2]
  double pa_rate = 0.0;  ///< [Pa/s]
  double pb_rate = 0.0;  ///< [Pa/s]
};

/// What is held over one integrator stage.
struct StageInputs {
  double motor_torque_nm = 0.0;  ///< delivered by the motor, at the motor axis
  TargetPoint target;            ///< of the active patient
  double spasm_nm = 0.0;         ///< the patient's spasm at the stage's time (HumanParams)
};

/// The torques of one evaluation [N m], each as it acts on the joint unless its name says
/// otherwise (positive towards increasing q).
struct JointForces {
  double pneumatic_nm = 0.0;       ///< Qp (3)
  double gravity_nm = 0.0;         ///< Qg (10): the torque that holds the load (gravity acts -Qg)
  double friction_nm = 0.0;        ///< Qfr (11), regularised: opposes q' (acts -Qfr)
  double end_stop_nm = 0.0;        ///< contact torque of the end stops
  double human_nm = 0.0;           ///< Qh (14): patient on exoskeleton
  double transmission_nm = 0.0;    ///< drive train on the joint: n e (Qm - Jr n q'')
  double motor_nm = 0.0;           ///< Qm, at the motor axis
  double efficiency_factor = 1.0;  ///< e = 1/C applied to the gearhead's torque
  double qdd_rad_s2 = 0.0;
};

/// Energy of the joint [J], zero points arbitrary but fixed. Conserved in the frictionless model
/// with the drive disabled, valves closed, no leak, no human and no end-stop damping at work.
struct EnergyBreakdown {
  double kinetic_j = 0.0;         ///< (Jl + Jr n^2) q'^2 / 2
  double gravity_j = 0.0;         ///< M g (rho1 cos q + rho2 sin q), whose dq is Qg (10)
  double muscle_elastic_j = 0.0;  ///< -k0 Phi(x), both bundles
  double gas_j = 0.0;             ///< closed-volume gas energy, both bundles
  double end_stop_j = 0.0;        ///< K delta^2 / 2
  [[nodiscard]] double total() const {
    return kinetic_j + gravity_j + muscle_elastic_j + gas_j + end_stop_j;
  }
};

/// The fastest rates of the model at its stiffest [1/s]; times the sub-step they must stay well
/// inside RK4's stability interval (docs/simulation.md).
struct StiffnessEstimate {
  double end_stop_omega = 0.0;    ///< sqrt(K / J_min)
  double end_stop_damping = 0.0;  ///< c / J_min
  double coulomb_band = 0.0;      ///< Tc / (band J_min)
  double efficiency_band = 0.0;   ///< n Qm_max (1/eta - eta) / 2 x 1.5 / (band J_min)
  double valve_laminar = 0.0;     ///< n R T dm'/dp / V_min, the largest orifice at equal pressures
  double regulator_loop = 0.0;    ///< n R T m'_choked / (band V_min)
  double human_damping = 0.0;     ///< (Kd + b) / J_min
};

class JointDynamics {
 public:
  JointDynamics(const core::JointProfile& joint, const SimConfig& config, double gravity_m_s2);

  [[nodiscard]] JointDerivative evaluate(const JointState& s, const StageInputs& in,
                                         const BundleDrive& a, const BundleDrive& b,
                                         JointForces* forces) const noexcept;
  [[nodiscard]] EnergyBreakdown energy(const JointState& s) const noexcept;
  [[nodiscard]] StiffnessEstimate stiffness(double motor_limit_nm) const noexcept;

  void setLoad(LoadChoice load) noexcept;
  void setFrictionless(bool frictionless) noexcept { frictionless_ = frictionless; }
  void setGravity(double gravity_m_s2) noexcept { gravity_m_s2_ = gravity_m_s2; }
  void setLocked(bool locked) noexcept { locked_ = locked; }

  [[nodiscard]] const core::JointProfile& profile() const noexcept { return joint_; }
  [[nodiscard]] const core::LoadParams& load() const noexcept { return load_; }
  [[nodiscard]] LoadChoice loadChoice() const noexcept { return load_choice_; }
  [[nodiscard]] const PneumaticBundleSim& bundleA() const noexcept { return bundle_a_; }
  [[nodiscard]] const PneumaticBundleSim& bundleB() const noexcept { return bundle_b_; }
  [[nodiscard]] HumanModel& human() noexcept { return human_; }
  [[nodiscard]] const HumanModel& human() const noexcept { return human_; }
  [[nodiscard]] double gearRatio() const noexcept { return n_; }
  [[nodiscard]] bool locked() const noexcept { return locked_; }
  /// Contractions of bundles a, b at q: (1) r (q_max - q), (2) r (q - q_min) [m].
  [[nodiscard]] double contractionA(double q_rad) const noexcept;
  [[nodiscard]] double contractionB(double q_rad) const noexcept;

 private:
  [[nodiscard]] double endStopTorqueNm(double q_rad, double qd_rad_s) const noexcept;

  core::JointProfile joint_;
  core::LoadParams load_;
  LoadChoice load_choice_ = LoadChoice::kExoskeleton;
  core::BundleMounting mounting_;
  PneumaticBundleSim bundle_a_;
  PneumaticBundleSim bundle_b_;
  HumanModel human_;
  EndStopParams end_stop_;
  FrictionSimParams friction_;
  double n_ = 1.0;
  double reflected_inertia_kgm2_ = 0.0;  // Jr n^2
  double jr_n_kgm2_ = 0.0;               // Jr n: the shaft torque per joint acceleration
  double e_motor_drives_ = 1.0;          // 1/C by core::efficiencyFunction, per power flow
  double e_load_drives_ = 1.0;
  double e_mid_ = 1.0;                // their mean, the blend's value at q' = 0
  double inv_coulomb_band_ = 0.0;     // [s/rad]
  double inv_efficiency_band_ = 0.0;  // [s/rad]
  double gravity_m_s2_ = 9.81;
  bool frictionless_ = false;
  bool locked_ = false;
};

}  // namespace hybridarm::device
