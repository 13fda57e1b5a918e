#include "core/control/hybrid_controller.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/model/units.h"

namespace hybridarm::core {
namespace {

class HybridControllerTest : public ::testing::Test {
 protected:
  JointProfile j2_ = defaultProfile().joints.front();
  static constexpr double kT = 1e-3;

  ControllerConfig robotHold(double q_deg) const {
    ControllerConfig c;
    c.mode = ControlMode::kRobotInCharge;
    c.stiffness_nm_per_rad = 200.0;
    c.damping_nms_per_rad = 8.0;
    c.use_arm_load = true;
    c.trajectory.kind = TrajectoryKind::kHold;
    c.trajectory.q_from_rad = degToRad(q_deg);
    c.pneumatic.mode = PneumaticMode::kFixed;
    return c;
  }
  JointSensors at(double q_deg, double pa = 0.0, double pb = 0.0) const {
    JointSensors s;
    s.q_rad = degToRad(q_deg);
    s.pa_kpa = pa;
    s.pb_kpa = pb;
    s.drive_state = DriveState::kEnabled;
    return s;
  }
  /// Runs n cycles at a fixed angle and pressures, the drive delivering the torque it was asked
  /// for the cycle before (its actual value, as the Qh estimate reads it).
  JointControllerOutputs runDelivering(HybridController& c, JointSensors s, int n) {
    JointCommand cmd;
    JointControllerOutputs out;
    for (int i = 0; i < n; ++i) {
      c.update(s, cmd, out);
      s.motor_torque_actual_nm = cmd.motor_torque_nm;
    }
    return out;
  }
  /// Runs n cycles at a fixed measurement: the largest change of Q = Qp + Qe from one cycle to the
  /// next, starting from `prev`, which is left at the last cycle's outputs.
  static double worstTorqueStep(HybridController& c, const JointSensors& s,
                                JointControllerOutputs& prev, int n) {
    double worst = 0.0;
    JointCommand cmd;
    JointControllerOutputs out;
    for (int i = 0; i < n; ++i) {
      c.update(s, cmd, out);
      worst = std::max(worst, std::abs((out.qe_nm + out.qp_nm) - (prev.qe_nm + prev.qp_nm)));
      prev = out;
    }
    return worst;
  }
  /// Runs n cycles at a fixed measurement and returns the last outputs.
  JointControllerOutputs run(HybridController& c, const JointSensors& s, int n,
                             JointCommand* last = nullptr) {
    JointCommand cmd;
    JointControllerOutputs out;
    for (int i = 0; i < n; ++i) c.update(s, cmd, out);
    if (last != nullptr) *last = cmd;
    return out;
  }
};

TEST_F(HybridControllerTest, HoldAtRestCommandsGravityThroughEquations5And16) {
  HybridController c(j2_, 9.81, kT, robotHold(235.0));
  const auto s = at(235.0, 0.0, 100.0);
  c.start(s);
  JointCommand cmd;
  const auto out = run(c, s, 1000, &cmd);
  // At rest on target: Q = Qg(235 deg) = 9.705676 N m (arm load); Qp from the measured pressures.
  const double qp = pneumaticTorque(j2_.params.pneumatics, 0.0315,
                                    {degToRad(180.0), degToRad(290.0)}, 0.0, 100.0, degToRad(235.0))
                        .torque_nm;
  EXPECT_NEAR(out.qp_nm, qp, 1e-12);
  EXPECT_NEAR(out.qe_nm, 9.705676 - qp, 1e-4);  // (5) Qe = Q - Qp
  // q' = 0: zero power counts as motor driving, C = 1/eta: Qm = Qe / (0.89 * 20) (16)
  EXPECT_NEAR(out.qm_nm, out.qe_nm / 0.89 / 20.0, 1e-9);
  EXPECT_DOUBLE_EQ(cmd.motor_torque_nm, out.qm_nm);
  EXPECT_TRUE(cmd.enable);
}

TEST_F(HybridControllerTest, TorqueRampsInAfterStart) {
  HybridController c(j2_, 9.81, kT, robotHold(235.0));
  const auto s = at(235.0);
  c.start(s);
  JointCommand cmd;
  JointControllerOutputs out;
  c.update(s, cmd, out);
  const double first = std::abs(cmd.motor_torque_nm);
  run(c, s, 400, &cmd);
  EXPECT_LT(first, 0.01 * std::abs(cmd.motor_torque_nm));  // 1 ms of a 200 ms ramp
}

TEST_F(HybridControllerTest, MotorTorqueSaturatesAtTheGearheadLimit) {
  ControllerConfig cfg = robotHold(280.0);
  cfg.stiffness_nm_per_rad = 500.0;
  HybridController c(j2_, 9.81, kT, cfg);
  const auto s = at(185.0);  // 95 deg from the target: far beyond what the motor can give
  c.start(s);
  JointCommand cmd;
  run(c, s, 7000, &cmd);  // past the 6.2 s approach move (1.875 * 95 deg / 0.5 rad/s)
  EXPECT_NEAR(c.motorTorqueLimitNm(), 0.786517, 1e-6);  // min(0.868 peak, 7 / (10 * 0.89))
  EXPECT_DOUBLE_EQ(cmd.motor_torque_nm, c.motorTorqueLimitNm());
}

TEST_F(HybridControllerTest, ParameterChangeBlendsWithoutATorqueStep) {
  // Kd 200 -> 20 with the joint 10 deg off target: the spring torque falls by 180 * 0.1745 =
  // 31.4 N m. Over a 0.5 s blend at 1 kHz no cycle may change Q by more than 31.4 / 500 plus the
  // little the state changes (here none: the measurement is fixed).
  HybridController c(j2_, 9.81, kT, robotHold(245.0));
  const auto s = at(235.0);
  c.start(s);
  auto prev = run(c, s, 1000);  // past the enable ramp and the 0.65 s approach to 245 deg
  ControllerConfig soft = robotHold(245.0);
  soft.stiffness_nm_per_rad = 20.0;
  ASSERT_TRUE(c.configure(soft));
  const double worst_step = worstTorqueStep(c, s, prev, 1000);
  const JointControllerOutputs& out = prev;
  EXPECT_LT(worst_step, 180.0 * degToRad(10.0) / 500.0 * 1.05);
  // After the blend the new stiffness is fully in force: Q = Qg(245 deg) + 20 * 10 deg, the
  // feed-forward being evaluated on the reference in robot-in-charge mode.
  const double qg = gravityTorque(j2_.loads.exoskeleton_with_arm, 9.81, degToRad(245.0));
  EXPECT_NEAR(out.qe_nm + out.qp_nm, qg + 20.0 * degToRad(10.0), 0.01);
}

TEST_F(HybridControllerTest, StartFromAnywhereApproachesTheTrajectoryWithoutAJump) {
  ControllerConfig cfg = robotHold(235.0);
  cfg.trajectory.kind = TrajectoryKind::kSweep;
  cfg.trajectory.q0_rad = degToRad(235.0);
  cfg.trajectory.qm_rad = degToRad(40.0);
  cfg.trajectory.duration_s = 5.0;
  HybridController c(j2_, 9.81, kT, cfg);
  const auto s = at(200.0);
  c.start(s);
  JointCommand cmd;
  JointControllerOutputs out;
  c.update(s, cmd, out);
  EXPECT_NEAR(radToDeg(out.target_q_rad), 200.0, 1e-3);  // the reference starts where the joint is
}

TEST_F(HybridControllerTest, LowFrequencyPneumaticsTakeTheSteadyTorque) {
  ControllerConfig cfg = robotHold(235.0);
  cfg.pneumatic.mode = PneumaticMode::kLowFrequency;
  cfg.pneumatic.cocontraction_kpa = 0.0;
  HybridController c(j2_, 9.81, kT, cfg);
  const auto s = at(235.0);
  c.start(s);
  JointCommand cmd;
  run(c, s, 20000, &cmd);  // 20 s: long after the 0.5 Hz low-pass and the 300 kPa/s slew
  // The pressure loop asks for bundle b's pressure that balances Qg; a stays vented.
  const auto expected =
      balanceGravity(j2_.params.pneumatics, 0.0315, {degToRad(180.0), degToRad(290.0)},
                     j2_.loads.exoskeleton_with_arm, 9.81, degToRad(235.0), 0.0);
  EXPECT_NEAR(cmd.bundle_b.pressure_setpoint_kpa, expected.pb_kpa, 0.5);
  EXPECT_NEAR(cmd.bundle_a.pressure_setpoint_kpa, 0.0, 0.5);
  EXPECT_GT(cmd.bundle_b.inlet_opening, 0.0);  // measured 0 kPa: filling
}

TEST_F(HybridControllerTest, ResistiveLoadOpposesThePatientsMotion) {
  // Assist/resist with Kd = 0: the programmable load -(B q' + T tanh(q'/v)) against a joint
  // moving at a steady +0.5 rad/s: -(2 * 0.5 + 1.5 * tanh(0.5 / 0.05)) = -2.5 N m on top of Qf.
  ControllerConfig cfg;
  cfg.mode = ControlMode::kAssistResist;
  cfg.trajectory.kind = TrajectoryKind::kHold;
  cfg.trajectory.q_from_rad = degToRad(235.0);
  cfg.pneumatic.mode = PneumaticMode::kFixed;
  cfg.resist = {2.0, 1.5, 0.05};
  ControllerConfig free_cfg = cfg;
  free_cfg.resist = {0.0, 0.0, 0.05};
  HybridController resisting(j2_, 9.81, kT, cfg);
  HybridController free_moving(j2_, 9.81, kT, free_cfg);
  JointSensors s = at(230.0);
  resisting.start(s);
  free_moving.start(s);
  JointCommand cmd;
  JointControllerOutputs a;
  JointControllerOutputs b;
  for (int i = 0; i < 400; ++i) {
    s.q_rad += 0.5 * kT;
    resisting.update(s, cmd, a);
    free_moving.update(s, cmd, b);
  }
  EXPECT_NEAR((a.qe_nm + a.qp_nm) - (b.qe_nm + b.qp_nm), -(2.0 * 0.5 + 1.5 * std::tanh(10.0)),
              0.02);
}

// #20: arm-weight support. The patient carries their own arm in patient in charge; a support s
// makes the device carry that share of the arm's gravity torque (10), the exoskeleton's own
// included, at rest and changed bumplessly.
TEST_F(HybridControllerTest, ArmWeightSupportCarriesItsShareOfTheArmsWeightWithoutAStep) {
  ControllerConfig c;
  c.mode = ControlMode::kPatientInCharge;
  c.pneumatic.mode = PneumaticMode::kFixed;
  const double q = degToRad(235.0);
  const double exo = gravityTorque(j2_.loads.exoskeleton, 9.81, q);
  const double with_arm = gravityTorque(j2_.loads.exoskeleton_with_arm, 9.81, q);
  const auto s = at(235.0);
  for (const double support : {0.0, 0.5, 1.0}) {
    c.arm_support = support;
    HybridController h(j2_, 9.81, kT, c);
    h.start(s);
    const auto out = runDelivering(h, s, 500);
    EXPECT_NEAR(out.qe_nm + out.qp_nm, exo + support * (with_arm - exo), 1e-6) << support;
    // Carried by the model: the supported weight is not the patient's torque.
    EXPECT_NEAR(out.qh_estimate_nm, 0.0, 1e-6) << support;
  }
  c.arm_support = 0.0;
  HybridController h(j2_, 9.81, kT, c);
  h.start(s);
  auto prev = run(h, s, 500);
  c.arm_support = 0.5;
  ASSERT_TRUE(h.configure(c));
  const double worst_step = worstTorqueStep(h, s, prev, 1000);
  const JointControllerOutputs& out = prev;
  // Half the arm's 7.8 N m over the 0.5 s blend: no cycle steps more than its 1/500th.
  EXPECT_LT(worst_step, 0.5 * (with_arm - exo) / 500.0 * 1.05);
  EXPECT_NEAR(out.qe_nm + out.qp_nm, exo + 0.5 * (with_arm - exo), 1e-6);
  c.arm_support = 1.5;
  EXPECT_TRUE(checkControllerConfig(c, j2_));
}

// #20: the calibration's load adaptation carries what the model lacks, bounded, and the Qh
// estimate counts it as the model's.
TEST_F(HybridControllerTest, TheLoadAdaptationCarriesAHeavierArmWithinItsBound) {
  ControllerConfig c = robotHold(235.0);
  c.stiffness_nm_per_rad = 50.0;
  c.damping_nms_per_rad = 5.0;
  c.load_adaptation_s = 0.1;
  c.load_adaptation_max_nm = 6.0;
  HybridController h(j2_, 9.81, kT, c);
  // The joint held 2 deg below the target: the spring's 1.75 N m push integrates at Ta = 0.1 s.
  const auto s = at(233.0);
  h.start(s);
  // Robot in charge evaluates the feed-forward on the reference (235 deg).
  const double qg = gravityTorque(j2_.loads.exoskeleton_with_arm, 9.81, degToRad(235.0));
  const auto out = runDelivering(h, s, 3000);
  // Bounded at 6 N m above the model's gravity, the push still acting on top of it.
  EXPECT_NEAR(out.qe_nm + out.qp_nm - out.qd_nm - qg, 6.0, 0.05);
  // The estimate keeps what the spring pushes against (the joint is held 2 deg off), but not the
  // adapted 6 N m: counted as the patient's, it would read -5.5 N m.
  EXPECT_LT(std::abs(out.qh_estimate_nm), 3.0) << out.qh_estimate_nm;
}

// #20 part 4, the friction observer: where the patient leads, the model's velocity comes from the
// motor's encoder through the gear, and the Coulomb sign band narrows to 0.007 rad/s. Here the
// joint creeps at 0.05 rad/s below the joint encoder's step (it reads one angle throughout) while
// the motor's encoder sees it: only the observer compensates that motion's friction (11).
TEST_F(HybridControllerTest, TheFrictionObserverReadsACreepingMotionFromTheMotorsEncoder) {
  ControllerConfig c;
  c.mode = ControlMode::kPatientInCharge;
  c.pneumatic.mode = PneumaticMode::kFixed;
  c.inertia_compensation = 0.0;
  const double n = j2_.params.drive_train.gearRatio();
  const double v = 0.05;  // rad/s at the joint
  const auto torque_after = [&](bool observe, bool motor_valid) {
    c.observe_friction = observe;
    HybridController h(j2_, 9.81, kT, c);
    JointSensors s = at(235.0);
    s.motor_position_valid = motor_valid;
    s.motor_position_rad = 1000.0;  // counted from the drive's power-up, not from q = 0
    h.start(s);
    JointCommand cmd;
    JointControllerOutputs out;
    for (int i = 1; i <= 500; ++i) {
      s.motor_position_rad = 1000.0 + n * v * kT * i;
      h.update(s, cmd, out);
    }
    return out;
  };
  const auto joint_only = torque_after(false, true);
  const auto observed = torque_after(true, true);
  const auto without_position = torque_after(true, false);
  const auto& dt = j2_.params.drive_train;
  // Q = Qf: N v + Tc tanh(v / 0.007) more than the joint encoder's standstill gives.
  EXPECT_NEAR((observed.qe_nm + observed.qp_nm) - (joint_only.qe_nm + joint_only.qp_nm),
              dt.viscous_friction_nms * v + dt.coulomb_friction_nm * std::tanh(v / 0.007), 1e-3);
  // The Qh estimate subtracts the same model, sign(q') of (11) unsmoothed.
  EXPECT_NEAR(observed.qr_nm - joint_only.qr_nm,
              dt.viscous_friction_nms * v + dt.coulomb_friction_nm, 1e-3);
  // A drive that does not report its position leaves the joint encoder's estimate in force.
  EXPECT_DOUBLE_EQ(without_position.qe_nm + without_position.qp_nm,
                   joint_only.qe_nm + joint_only.qp_nm);
  // Robot in charge leads on its reference: the observer is refused there, for the GUI and the
  // CLI alike (checkControllerConfig, which both run).
  ControllerConfig robot = robotHold(235.0);
  robot.observe_friction = true;
  const auto why = checkControllerConfig(robot, j2_);
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("friction observer"), std::string::npos) << *why;
  EXPECT_THROW(HybridController(j2_, 9.81, kT, robot), std::invalid_argument);
}

// #20 part 5: an arm the bundles cannot balance sags while the torque ramps in after an enable.
// The controller takes it where it is (no push of Kd toward the start, which the reflex would
// yield to), then gives the sag back to the plan by a minimum-jerk move, the plan's clock
// unchanged.
TEST_F(HybridControllerTest, TheEnableRampCatchesASaggingArmAndThenGivesTheSagBack) {
  HybridController h(j2_, 9.81, kT, robotHold(235.0));
  JointSensors s = at(235.0);
  h.start(s);
  JointCommand cmd;
  JointControllerOutputs out;
  const double sag_rad_s = degToRad(10.0);  // 2 deg over the 0.2 s ramp
  double worst_push = 0.0;
  for (int i = 1; i <= 200; ++i) {
    s.q_rad = degToRad(235.0) - sag_rad_s * kT * i;
    h.update(s, cmd, out);
    worst_push = std::max(worst_push, std::abs(out.qd_nm));
  }
  // Only the damping acts against the sag: Bd q' = 8 x 0.175 = 1.4 N m, not Kd's 200 x 0.035.
  EXPECT_LT(worst_push, 8.0 * sag_rad_s * 1.2);
  EXPECT_NEAR(out.target_q_rad, s.q_rad, 1e-3);
  // Held there, the arm is brought back to the plan's 235 deg within the release's move.
  const auto back = run(h, s, 1500);
  EXPECT_NEAR(radToDeg(back.target_q_rad), 235.0, 1e-9);
  EXPECT_NE(back.phase, static_cast<std::uint32_t>(ControllerPhase::kEngaging));

  // Yielded while the ramp caught the arm, and resumed later 3 deg lower: the plan restarts where
  // the joint is, with no stale sag added on top of it.
  HybridController y(j2_, 9.81, kT, robotHold(235.0));
  JointSensors low = at(235.0);
  y.start(low);
  for (int i = 1; i <= 100; ++i) {
    low.q_rad = degToRad(235.0) - sag_rad_s * kT * i;
    y.update(low, cmd, out);
  }
  y.yieldToPatient();
  low = at(232.0);
  run(y, low, 500);
  y.resume(low.q_rad);
  double lowest_target_deg = 360.0;
  for (int i = 0; i < 300; ++i) {  // the approach from 232 deg back up to the plan's 235 deg
    y.update(low, cmd, out);
    lowest_target_deg = std::min(lowest_target_deg, radToDeg(out.target_q_rad));
  }
  EXPECT_NEAR(lowest_target_deg, 232.0, 0.01);
}

TEST_F(HybridControllerTest, InvalidConfigurationIsRefusedWithTheReason) {
  ControllerConfig cfg = robotHold(235.0);
  cfg.mode = ControlMode::kPatientInCharge;
  cfg.stiffness_nm_per_rad = 50.0;
  const auto why = checkControllerConfig(cfg, j2_);
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("stiffness Kd = 50"), std::string::npos) << *why;
  EXPECT_NE(why->find("[0, 5]"), std::string::npos) << *why;
  EXPECT_THROW(HybridController(j2_, 9.81, kT, cfg), std::invalid_argument);
  cfg = robotHold(300.0);
  EXPECT_NE(checkControllerConfig(cfg, j2_)->find("hold position"), std::string::npos);
  cfg = robotHold(235.0);
  cfg.trajectory.kind = TrajectoryKind::kHarmonic;
  cfg.trajectory.q0_rad = degToRad(235.0);
  cfg.trajectory.qm_rad = degToRad(20.0);
  cfg.trajectory.duration_s = 10.0;
  ASSERT_FALSE(checkControllerConfig(cfg, j2_).has_value()) << *checkControllerConfig(cfg, j2_);
  cfg.trajectory.fade_out_s = -1.0;
  EXPECT_NE(checkControllerConfig(cfg, j2_)->find("fade-out time = -1"), std::string::npos);
  cfg.trajectory.fade_out_s = std::nan("");
  EXPECT_NE(checkControllerConfig(cfg, j2_)->find("fade-out time"), std::string::npos);
  cfg.trajectory.fade_out_s = 1.0;
  cfg.trajectory.fade_in_s = 601.0;
  EXPECT_NE(checkControllerConfig(cfg, j2_)->find("fade-in time = 601"), std::string::npos);
}

}  // namespace
}  // namespace hybridarm::core
