#pragma once
/// The hybrid impedance controller of one joint (the paper's Figure 3): the joint torque command
/// (4) Q = Qd + Qf - Qh with Qd = Kd (qd - q) + Bd (qd' - q'), the feed-forward Qf from the
/// resistance model (9), the pneumatic drive taking the command's low-frequency part through a
/// pressure allocator and pressure loops, and the motor taking Qe = Q - Qp (5) converted by (16).
/// Units SI, pressures kPa. Thread: the real-time thread only. update() allocates nothing, takes
/// no lock and never throws; the constructor throws std::invalid_argument for a bad configuration.

#include "core/control/controller_config.h"
#include "core/control/pressure_allocation.h"
#include "core/control/pressure_controller.h"
#include "core/control/state_estimator.h"
#include "core/plant/plant.h"
#include "core/rt/telemetry_sample.h"

namespace hybridarm::core {

/// Where the controller stands, reported as JointControllerOutputs::phase.
enum class ControllerPhase : std::uint32_t {
  kIdle = 0,       ///< not driving
  kEngaging = 1,   ///< enable ramp or the approach move to the trajectory's start
  kFollowing = 2,  ///< on the trajectory (or transparent, patient in charge)
  kFinished = 3,   ///< past the trajectory's end, holding its final point
  kYielded = 4,    ///< the interaction reflex made it yield: transparent until a resume (#16)
};

class HybridController {
 public:
  HybridController(const JointProfile& joint, double gravity_m_s2, double period_s,
                   const ControllerConfig& config, const ControllerTuning& tuning = {});

  /// Takes a new configuration; the change blends in over config.blend_time_s (bumpless).
  /// The configuration must have passed checkControllerConfig() on the non-real-time side (it
  /// allocates); here only a non-positive blend time is refused (false, nothing changes).
  bool configure(const ControllerConfig& config) noexcept;
  [[nodiscard]] const ControllerConfig& config() const noexcept { return config_; }

  /// Re-anchors on the measured state before the first update after an enable: estimator at the
  /// measured angle, set-points at the measured pressures, torque ramping in, trajectory reached
  /// by a minimum-jerk move from where the joint is.
  void start(const JointSensors& measured) noexcept;

  /// The interaction-torque reflex (core/safety/interaction_monitor.h): stop pushing toward the
  /// target at once, no blending (Qd of (4) zero, the feed-forward on the estimate): transparent,
  /// as in patient in charge, until resume().
  void yieldToPatient() noexcept;
  /// Tracks again after a yield: the trajectory restarts where the joint is (a minimum-jerk
  /// approach to its start when it has to); the motor is not ramped anew.
  void resume(double q_rad) noexcept;
  [[nodiscard]] bool yielding() const noexcept { return yielding_; }
  /// The controller drives toward a target (robot in charge, assist, a patient-in-charge
  /// stiffness) and is not yielding: what the reflex judges.
  [[nodiscard]] bool tracking() const noexcept;

  /// One control period: fills the joint's command and the telemetry outputs.
  void update(const JointSensors& measured, JointCommand& command,
              JointControllerOutputs& outputs) noexcept;
  /// A cycle without fresh sensors while driving: the estimate is predicted and the trajectory's
  /// time advances, so the next update sees one period of motion, not two.
  void coast() noexcept;

  /// Largest motor torque the controller will command: min(drive peak, gearhead limit) [N m].
  [[nodiscard]] double motorTorqueLimitNm() const noexcept { return motor_limit_nm_; }
  /// Where the current trajectory's clock stands [s] (0 during the approach move).
  [[nodiscard]] double trajectoryTimeS() const noexcept { return trajectory_t_s_; }

 private:
  struct Reference {
    double q_rad, qd_rad_s, qdd_rad_s2;
    bool finished;
  };
  void restartTrajectory(double from_q_rad) noexcept;
  Reference reference() noexcept;
  /// The plan as the enable ramp catches the arm, and gives its sag back after it.
  Reference caught(const Reference& planned, const JointEstimate& est) noexcept;
  void release() noexcept;
  /// Qf = Qr (9) on `k`, sign(q') of (11) smoothed over `friction_band_rad_s`.
  double feedForward(const JointKinematics& k, double c, double friction_band_rad_s) const noexcept;
  /// The estimate where the patient leads: the joint encoder's angle, and with the friction
  /// observer the motor encoder's velocity and acceleration.
  [[nodiscard]] JointKinematics patientKinematics(const JointEstimate& est) const noexcept;
  void observeMotor(const JointSensors& measured) noexcept;
  /// The friction observer is on and follows the drive's position.
  [[nodiscard]] bool observing() const noexcept {
    return config_.observe_friction && motor_observed_;
  }
  /// Where the feed-forward is evaluated, and the band of sign(q') there.
  struct FeedForwardPoint {
    JointKinematics k;
    double friction_band_rad_s;
  };
  [[nodiscard]] FeedForwardPoint feedForwardPoint(const JointKinematics& k_est,
                                                  const Reference& ref) const noexcept;
  [[nodiscard]] double patientFrictionBand() const noexcept;
  [[nodiscard]] ControllerPhase phaseAt(const Reference& ref) const noexcept;
  /// Qd of (4) with the damping Bd, and assist/resist's load [N m at the joint].
  void adaptLoad(bool tracks) noexcept;
  [[nodiscard]] double impedanceTorque(const JointEstimate& est, const Reference& ref,
                                       bool tracks) noexcept;
  /// Q with the bumpless offset of a change, blended out over blend_time_s [N m].
  [[nodiscard]] double blended(double q_new) noexcept;
  /// Qr of the model and the estimate of Qh, into `outputs`.
  void reportModel(const JointSensors& measured, const JointKinematics& k_est, double c_drive,
                   double qp, JointControllerOutputs& outputs) const noexcept;
  void updatePneumatics(const JointSensors& measured, double q_command_nm,
                        JointCommand& command) noexcept;
  void refreshLoad() noexcept;

  double last_qd_nm_ = 0.0;  // Qd of the last update
  double adapted_nm_ = 0.0;  // the calibration's load adaptation (config_.load_adaptation_s)
  bool yielding_ = false;
  JointParams joint_;
  JointLoads loads_;
  double gravity_m_s2_;
  double period_s_;
  ControllerTuning tuning_;
  ControllerConfig config_;
  LoadParams load_;
  BundleMounting mounting_;
  double motor_limit_nm_;

  JointStateEstimator estimator_;
  JointStateEstimator motor_estimator_;  // the friction observer's: the motor's encoder / n
  double motor_offset_rad_ = 0.0;        // joint angle less motor position / n, at the start
  bool motor_observed_ = false;          // motor_estimator_ has followed the drive's position
  PressureController loop_a_;
  PressureController loop_b_;

  TrajectorySpec approach_;
  bool approaching_ = false;
  double catch_offset_rad_ = 0.0;  // the estimate less the plan while the ramp catches the arm
  TrajectorySpec release_;         // the offset's minimum-jerk return to the plan
  double release_t_s_ = 0.0;
  bool releasing_ = false;
  double trajectory_t_s_ = 0.0;

  bool rebase_pending_ = false;
  double offset_nm_ = 0.0;
  double offset_step_nm_ = 0.0;
  double last_q_nm_ = 0.0;
  double ramp_ = 0.0;

  double lowpass_q_nm_ = 0.0;
  double lowpass_alpha_ = 0.0;
  double setpoint_a_kpa_ = 0.0;
  double setpoint_b_kpa_ = 0.0;
  PressurePair balance_;
  double load_viscous_nms_ = 0.0;  // JointLoads::arm_viscous_nms when the arm is carried
  double last_qe_nm_ = 0.0;
};

}  // namespace hybridarm::core
