#include "core/control/hybrid_controller.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace hybridarm::core {
namespace {

constexpr double kApproachMinDurationS = 0.3;
constexpr double kApproachThresholdRad = 1e-4;

}  // namespace

HybridController::HybridController(const JointProfile& joint, double gravity_m_s2, double period_s,
                                   const ControllerConfig& config, const ControllerTuning& tuning)
    : joint_(joint.params),
      loads_(joint.loads),
      gravity_m_s2_(gravity_m_s2),
      period_s_(period_s),
      tuning_(tuning),
      config_(config),
      mounting_{joint.params.geometry.bundle_q_min_rad, joint.params.geometry.bundle_q_max_rad},
      motor_limit_nm_(std::min(joint.params.drive_train.motor_peak_torque_nm,
                               joint.params.drive_train.gearheadLimitedMotorTorqueNm())),
      estimator_(tuning.estimator, period_s),
      motor_estimator_(tuning.estimator, period_s),
      loop_a_(tuning.pressure_loop, period_s),
      loop_b_(tuning.pressure_loop, period_s) {
  if (auto error = checkControllerConfig(config, joint)) throw std::invalid_argument(*error);
  if (!(tuning.enable_ramp_s > 0.0)) throw std::invalid_argument("enable_ramp_s must be positive");
  if (!(tuning.friction_band_rad_s > 0.0) || !(tuning.observed_friction_band_rad_s > 0.0))
    throw std::invalid_argument("the friction bands must be positive");
  refreshLoad();
}

void HybridController::refreshLoad() noexcept {
  load_ = config_.use_arm_load ? loads_.exoskeleton_with_arm : loads_.exoskeleton;
  // A calibrated relaxed arm's own viscosity is the device's load only when it carries the arm.
  load_viscous_nms_ = config_.use_arm_load ? loads_.arm_viscous_nms : 0.0;
  if (!config_.use_arm_load && config_.arm_support > 0.0) {
    // Arm-weight support: gravity (10) is linear in M rho, so the supported share of the arm's
    // moment joins the exoskeleton's; the inertia stays the exoskeleton's (the patient moves
    // their own arm). M rho = Me rhoe + s (Mwa rhowa - Me rhoe), the mass kept at Me.
    const LoadParams& e = loads_.exoskeleton;
    const LoadParams& wa = loads_.exoskeleton_with_arm;
    if (e.mass_kg > 0.0) {
      const Eigen::Vector2d moment =
          e.mass_kg * e.com_m + config_.arm_support * (wa.mass_kg * wa.com_m - e.mass_kg * e.com_m);
      load_.com_m = moment / e.mass_kg;
    }
  }
  lowpass_alpha_ =
      1.0 - std::exp(-2.0 * std::numbers::pi * config_.pneumatic.lowpass_hz * period_s_);
  balance_ = balanceGravity(joint_.pneumatics, joint_.geometry.pulley_radius_m, mounting_, load_,
                            gravity_m_s2_, config_.pneumatic.balance_q0_rad,
                            config_.pneumatic.cocontraction_kpa);
}

bool HybridController::configure(const ControllerConfig& config) noexcept {
  if (!std::isfinite(config.blend_time_s) || config.blend_time_s <= 0.0) return false;
  const bool new_motion = config.mode != config_.mode || !(config.trajectory == config_.trajectory);
  config_ = config;
  refreshLoad();
  if (new_motion) restartTrajectory(estimator_.estimate().q_rad);
  rebase_pending_ = true;  // the offset is taken at the next update, against the torque in force
  return true;
}

void HybridController::observeMotor(const JointSensors& measured) noexcept {
  // The motor's encoder counts from the drive's power-up: it is read relative to the joint angle
  // at the start, and a drive that stops reporting its position leaves the observer to the joint
  // encoder until the next start.
  if (!measured.motor_position_valid) {
    motor_observed_ = false;
    return;
  }
  if (motor_observed_)
    motor_estimator_.update(measured.motor_position_rad / joint_.drive_train.gearRatio() +
                            motor_offset_rad_);
}

JointKinematics HybridController::patientKinematics(const JointEstimate& est) const noexcept {
  if (!observing()) return {est.q_rad, est.qd_rad_s, est.qdd_rad_s2};
  const JointEstimate& m = motor_estimator_.estimate();
  return {est.q_rad, m.qd_rad_s, m.qdd_rad_s2};
}

void HybridController::start(const JointSensors& measured) noexcept {
  estimator_.reset(measured.q_rad);
  motor_estimator_.reset(measured.q_rad);
  motor_observed_ = measured.motor_position_valid;
  motor_offset_rad_ = measured.q_rad - measured.motor_position_rad / joint_.drive_train.gearRatio();
  loop_a_.reset();
  loop_b_.reset();
  setpoint_a_kpa_ = measured.pa_kpa;
  setpoint_b_kpa_ = measured.pb_kpa;
  lowpass_q_nm_ = pneumaticTorque(joint_.pneumatics, joint_.geometry.pulley_radius_m, mounting_,
                                  measured.pa_kpa, measured.pb_kpa, measured.q_rad)
                      .torque_nm;
  restartTrajectory(measured.q_rad);
  yielding_ = false;
  offset_nm_ = 0.0;
  offset_step_nm_ = 0.0;
  rebase_pending_ = false;
  ramp_ = 0.0;
  catch_offset_rad_ = 0.0;
  releasing_ = false;
  adapted_nm_ = 0.0;
  last_q_nm_ = 0.0;
  last_qe_nm_ = 0.0;
}

void HybridController::yieldToPatient() noexcept {
  yielding_ = true;
  offset_nm_ = 0.0;  // no bumpless blend: the reflex must stop the push within a cycle
  offset_step_nm_ = 0.0;
  rebase_pending_ = false;
}

void HybridController::resume(double q_rad) noexcept {
  if (!yielding_) return;
  yielding_ = false;
  restartTrajectory(q_rad);
}

bool HybridController::tracking() const noexcept {
  return !yielding_ &&
         (config_.mode != ControlMode::kPatientInCharge || config_.stiffness_nm_per_rad > 0.0);
}

void HybridController::restartTrajectory(double from_q_rad) noexcept {
  trajectory_t_s_ = 0.0;
  // A plan that starts where the joint is has no sag to give back (a resume, a new motion).
  catch_offset_rad_ = 0.0;
  releasing_ = false;
  const double start = evaluateTrajectory(config_.trajectory, 0.0).q_rad;
  approaching_ = std::abs(start - from_q_rad) > kApproachThresholdRad;
  if (approaching_)
    approach_ =
        minimumJerkMove(from_q_rad, start, config_.approach_speed_rad_s, kApproachMinDurationS);
}

HybridController::Reference HybridController::reference() noexcept {
  if (approaching_) {
    const TrajectorySample s = evaluateTrajectory(approach_, trajectory_t_s_);
    if (!s.finished) return {s.q_rad, s.qd_rad_s, s.qdd_rad_s2, false};
    approaching_ = false;
    trajectory_t_s_ = 0.0;
  }
  const TrajectorySample s = evaluateTrajectory(config_.trajectory, trajectory_t_s_);
  return {s.q_rad, s.qd_rad_s, s.qdd_rad_s2, s.finished};
}

double HybridController::feedForward(const JointKinematics& k, double c,
                                     double friction_band_rad_s) const noexcept {
  const auto& dt = joint_.drive_train;
  const double inertia = motorInertiaTorque(dt, dt.gearRatio(), c, k.qdd_rad_s2) +  // (12)
                         loadInertiaTorque(load_, k.qdd_rad_s2);                    // (13)
  const double friction =
      (dt.viscous_friction_nms + load_viscous_nms_) * k.qd_rad_s +
      dt.coulomb_friction_nm * std::tanh(k.qd_rad_s / friction_band_rad_s);  // (11)
  return config_.inertia_compensation * inertia + friction +
         gravityTorque(load_, gravity_m_s2_, k.q_rad);  // (10)
}

void HybridController::updatePneumatics(const JointSensors& measured, double q_command_nm,
                                        JointCommand& command) noexcept {
  const auto& p = config_.pneumatic;
  double target_a = p.pa_kpa;
  double target_b = p.pb_kpa;
  if (p.mode == PneumaticMode::kLowFrequency) {
    lowpass_q_nm_ += lowpass_alpha_ * (q_command_nm - lowpass_q_nm_);
    const PressurePair pair =
        allocatePressures(joint_.pneumatics, joint_.geometry.pulley_radius_m, mounting_,
                          measured.q_rad, lowpass_q_nm_, p.cocontraction_kpa);
    target_a = pair.pa_kpa;
    target_b = pair.pb_kpa;
  } else if (p.mode == PneumaticMode::kGravityBalance) {
    target_a = balance_.pa_kpa;
    target_b = balance_.pb_kpa;
  }
  const double max_step = p.rate_limit_kpa_s * period_s_;
  setpoint_a_kpa_ += std::clamp(target_a - setpoint_a_kpa_, -max_step, max_step);
  setpoint_b_kpa_ += std::clamp(target_b - setpoint_b_kpa_, -max_step, max_step);
  command.bundle_a = loop_a_.update(setpoint_a_kpa_, measured.pa_kpa);
  command.bundle_b = loop_b_.update(setpoint_b_kpa_, measured.pb_kpa);
}

double HybridController::impedanceTorque(const JointEstimate& est, const Reference& ref,
                                         bool tracks) noexcept {
  double qd_term = 0.0;  // Qd of (4) with the damping Bd
  if (tracks) {
    qd_term = config_.stiffness_nm_per_rad * (ref.q_rad - est.q_rad) +
              config_.damping_nms_per_rad * (ref.qd_rad_s - est.qd_rad_s);
  }
  last_qd_nm_ = qd_term;
  double load_term = 0.0;
  if (config_.mode == ControlMode::kAssistResist && !yielding_) {
    const auto& r = config_.resist;
    load_term = -(r.viscous_nms_per_rad * est.qd_rad_s +
                  r.constant_nm * std::tanh(est.qd_rad_s / r.velocity_band_rad_s));
  }
  return qd_term + load_term;
}

void HybridController::adaptLoad(bool tracks) noexcept {
  // The calibration's weighing: d/dt Qa = Qd / Ta, |Qa| <= bound. Frozen while yielded: the arm
  // keeps the weight found so far, and nothing pushes toward the target.
  if (config_.load_adaptation_s <= 0.0 || !tracks) return;
  const double bound = config_.load_adaptation_max_nm;
  adapted_nm_ =
      std::clamp(adapted_nm_ + last_qd_nm_ * period_s_ / config_.load_adaptation_s, -bound, bound);
}

double HybridController::blended(double q_new) noexcept {
  if (rebase_pending_) {
    offset_nm_ = last_q_nm_ - q_new;
    offset_step_nm_ = std::abs(offset_nm_) * period_s_ / config_.blend_time_s;
    rebase_pending_ = false;
  }
  offset_nm_ -= std::clamp(offset_nm_, -offset_step_nm_, offset_step_nm_);
  last_q_nm_ = q_new + offset_nm_;
  return last_q_nm_;
}

void HybridController::coast() noexcept {
  estimator_.coast();
  motor_estimator_.coast();
  trajectory_t_s_ += period_s_;
}

HybridController::Reference HybridController::caught(const Reference& planned,
                                                     const JointEstimate& est) noexcept {
  // While the torque ramps in after an enable, a tracking controller takes the arm where it is:
  // the reference's angle is the estimate's (gravity and damping, no push of Kd toward a target).
  // An arm heavier than the bundles can balance sags until the drive holds it; pushed back toward
  // the angle it started from, Kd's torque crossed the reflex's yield threshold within 80 ms (#20,
  // docs/control.md). Once the ramp is done the sag is given back by a minimum-jerk move, on top of
  // the plan, whose clock runs on as before.
  if (ramp_ < 1.0) {
    catch_offset_rad_ = est.q_rad - planned.q_rad;
    return {est.q_rad, planned.qd_rad_s, planned.qdd_rad_s2, planned.finished};
  }
  if (!releasing_) return planned;
  const TrajectorySample s = evaluateTrajectory(release_, release_t_s_);
  release_t_s_ += period_s_;
  if (s.finished) releasing_ = false;
  return {planned.q_rad + s.q_rad, planned.qd_rad_s + s.qd_rad_s, planned.qdd_rad_s2 + s.qdd_rad_s2,
          planned.finished};
}

void HybridController::release() noexcept {
  releasing_ = std::abs(catch_offset_rad_) > kApproachThresholdRad;
  release_t_s_ = 0.0;
  if (releasing_)
    release_ = minimumJerkMove(catch_offset_rad_, 0.0, config_.approach_speed_rad_s,
                               kApproachMinDurationS);
}

HybridController::FeedForwardPoint HybridController::feedForwardPoint(
    const JointKinematics& k_est, const Reference& ref) const noexcept {
  // Feed-forward Qf = Qr (9): on the reference when the robot leads the motion, on the estimate
  // when the patient does (transparency must follow the patient, not a plan).
  // Yielded to the patient (#16): the weight and the friction on the estimate, not its inertia:
  // compensating the estimated acceleration would add to a spasm's push instead of giving way
  // to it (22 N m along an 8 N m spasm, measured).
  if (yielding_) return {{k_est.q_rad, k_est.qd_rad_s, 0.0}, patientFrictionBand()};
  if (config_.mode == ControlMode::kRobotInCharge)
    return {{ref.q_rad, ref.qd_rad_s, ref.qdd_rad_s2}, tuning_.friction_band_rad_s};
  return {k_est, patientFrictionBand()};
}

double HybridController::patientFrictionBand() const noexcept {
  return observing() ? tuning_.observed_friction_band_rad_s : tuning_.friction_band_rad_s;
}

ControllerPhase HybridController::phaseAt(const Reference& ref) const noexcept {
  if (yielding_) return ControllerPhase::kYielded;
  if (ramp_ < 1.0 || approaching_) return ControllerPhase::kEngaging;
  if (ref.finished) return ControllerPhase::kFinished;
  return ControllerPhase::kFollowing;
}

void HybridController::update(const JointSensors& measured, JointCommand& command,
                              JointControllerOutputs& outputs) noexcept {
  const auto& dt = joint_.drive_train;
  const double n = dt.gearRatio();
  const JointEstimate& est = estimator_.update(measured.q_rad);
  observeMotor(measured);
  const bool tracks = tracking();
  const Reference ref =
      tracks ? caught(reference(), est) : Reference{est.q_rad, est.qd_rad_s, est.qdd_rad_s2, false};
  trajectory_t_s_ += period_s_;

  // With the friction observer the estimate's velocity and acceleration are the motor encoder's.
  const JointKinematics k_est = patientKinematics(est);
  const FeedForwardPoint ff = feedForwardPoint(k_est, ref);
  const double c_drive =
      efficiencyFunction(powerFlowDirection(last_qe_nm_, k_est.qd_rad_s), dt.gearhead_efficiency);
  // (4) Q = Qd + Qf - Qh: the device has no interaction torque sensor, so the Qh term is zero,
  // as in both of the paper's simulated modes (docs/control.md).
  const double qd = impedanceTorque(est, ref, tracks);
  adaptLoad(tracks);
  const double q_cmd =
      blended(qd + adapted_nm_ + feedForward(ff.k, c_drive, ff.friction_band_rad_s));

  updatePneumatics(measured, q_cmd, command);
  const double qp = pneumaticTorque(joint_.pneumatics, joint_.geometry.pulley_radius_m, mounting_,
                                    measured.pa_kpa, measured.pb_kpa, measured.q_rad)
                        .torque_nm;  // (1)-(3) on the measurements
  // (5) Qe = Q - Qp. The enable ramp scales the motor's share only: at the first cycle the drives
  // together still give the Qp the joint had while disabled, so enabling is bumpless.
  const bool ramping = ramp_ < 1.0;
  ramp_ = std::min(1.0, ramp_ + period_s_ / tuning_.enable_ramp_s);
  if (tracks && ramping && ramp_ >= 1.0) release();  // the cycle the ramp completes
  const double qe = ramp_ * (q_cmd - qp);
  const double c =
      efficiencyFunction(powerFlowDirection(qe, k_est.qd_rad_s), dt.gearhead_efficiency);
  const double qm =
      std::clamp(motorTorqueFromJoint(qe, c, n), -motor_limit_nm_, motor_limit_nm_);  // (16)
  last_qe_nm_ = qe;

  command.enable = true;
  command.motor_torque_nm = qm;
  outputs.target_q_rad = ref.q_rad;
  outputs.qd_nm = last_qd_nm_;
  outputs.qp_nm = qp;
  outputs.qe_nm = qe;
  outputs.qm_nm = qm;
  reportModel(measured, k_est, c_drive, qp, outputs);
  outputs.phase = static_cast<std::uint32_t>(phaseAt(ref));
}

void HybridController::reportModel(const JointSensors& measured, const JointKinematics& k_est,
                                   double c_drive, double qp,
                                   JointControllerOutputs& outputs) const noexcept {
  // The model's Qr on the estimate, and Qh estimated as what the model cannot explain.
  const auto& dt = joint_.drive_train;
  const double n = dt.gearRatio();
  const double c_actual = efficiencyFunction(
      powerFlowDirection(measured.motor_torque_actual_nm, k_est.qd_rad_s), dt.gearhead_efficiency);
  const EvaluationConditions cond{n, c_drive, gravity_m_s2_, mounting_, 0.0, 0.0};
  const double qr_model =
      resistanceTorque(joint_, load_, cond, k_est).total_nm + load_viscous_nms_ * k_est.qd_rad_s;
  outputs.qr_nm = qr_model;
  // The load adaptation is the model's part of the torque (a heavier arm), not the patient's.
  outputs.qh_estimate_nm =
      qr_model + adapted_nm_ - qp - measured.motor_torque_actual_nm * n / c_actual;
}

}  // namespace hybridarm::core
