// `hybridarm-cli calibrate` (#20): the guarded calibration motion with a simulated arm the
// controller does not know (30 % heavier, its centre of mass 20 % further out, the friction 1.5
// times the profile's), the parameters it recovers, the calibration stored for the patient and
// used by their next sessions, and the ranges it refuses.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <string>
#include <tuple>
#include <vector>

#include "core/session/plant_truth.h"
#include "tests/support/run_process.h"

namespace hybridarm {
namespace {

using test::runProcess;

// The profile's arm is 3.472 kg at 0.2993 m (docs/simulation.md "The plant's truth").
const std::vector<std::string> kHeavierArm = {"--arm-mass-kg",    "4.514", "--arm-com-m", "0.3592",
                                              "--friction-scale", "1.5"};

class CalibrateCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("hybridarm_calibrate_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    std::filesystem::permissions(dir_, std::filesystem::perms::owner_all);
    db_ = (dir_ / "s.sqlite").string();
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  test::ProcessResult calibrate(std::vector<std::string> extra) {
    std::vector<std::string> args = {HYBRIDARM_CLI, "calibrate", "--patient-code", "P-7",
                                     "--db",        db_,         "--json"};
    args.insert(args.end(), extra.begin(), extra.end());
    return runProcess(args);
  }

  /// `run ARGS --db --patient-code P-7 --json` with the heavier arm.
  nlohmann::json run(std::vector<std::string> extra) {
    std::vector<std::string> args = {HYBRIDARM_CLI, "run",    "--duration",     "8",  "--db",
                                     db_,           "--json", "--patient-code", "P-7"};
    args.insert(args.end(), kHeavierArm.begin(), kHeavierArm.end());
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = runProcess(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return nlohmann::json::parse(r.out);
  }

  std::filesystem::path dir_;
  std::string db_;
};

TEST_F(CalibrateCommand, RecoversAHeavierArmAndItsFrictionAndStoresThem) {
  const auto r = calibrate(kHeavierArm);
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["session_id"].get<int>(), 1);
  EXPECT_EQ(j["calibration_id"].get<int>(), 1);
  const auto& id = j["identification"];
  core::PlantTruth truth;
  truth.arm_mass_kg = 4.514;
  truth.arm_com_m = 0.3592;
  truth.friction_scale = 1.5;
  const core::LoadParams hidden = core::plantTruthProfile(core::defaultProfile(), truth)
                                      .drivenJoint()
                                      .loads.exoskeleton_with_arm;
  // M g |rho|: 17.8 N m, 47 % above the profile's 12.09 N m.
  const double moment = 9.81 * hidden.mass_kg * hidden.com_m.norm();
  EXPECT_NEAR(id["gravity_moment_nm"]["value"].get<double>(), moment, 0.02 * moment) << id.dump(2);
  EXPECT_NEAR(id["inertia_kgm2"]["value"].get<double>(), hidden.inertia_kgm2,
              0.05 * hidden.inertia_kgm2);
  EXPECT_NEAR(id["coulomb_nm"]["value"].get<double>(), 0.54, 0.1 * 0.54);
  // The relaxed arm's own viscosity (0.1 N m s/rad, device/sim/human_model.h) is in N.
  EXPECT_NEAR(id["viscous_nms"]["value"].get<double>(), 0.375 + 0.1, 0.1 * 0.475);
  EXPECT_LT(id["relative_residual"].get<double>(), 0.05);
}

TEST_F(CalibrateCommand, ThePatientsNextSessionsModelTheArmByIt) {
  ASSERT_EQ(calibrate(kHeavierArm).exit_code, 0);
  // Robot in charge: without the calibration the heavier arm sags before the drive holds it and
  // the reflex yields; with it, the device is balanced for the arm and follows the sweep.
  const auto robot = run({"--mode", "robot", "--qm", "20", "--velocity-limit", "6.5"});
  ASSERT_TRUE(robot["arm_calibration"].is_object()) << robot.dump(2);
  EXPECT_EQ(robot["arm_calibration"]["id"].get<int>(), 1);
  EXPECT_EQ(robot["arm_calibration"]["session_id"].get<int>(), 1);
  EXPECT_LT(robot["rms_tracking_error_deg"].get<double>(), 0.2) << robot.dump(2);
  EXPECT_EQ(robot["faults"].get<int>(), 0);
  const auto uncalibrated =
      run({"--mode", "robot", "--qm", "20", "--velocity-limit", "6.5", "--without-calibration"});
  EXPECT_TRUE(uncalibrated["arm_calibration"].is_null());
  EXPECT_EQ(uncalibrated["rms_tracking_error_deg"].get<double>(), 0.0)
      << "the reflex yields at once: nothing is tracked";
  // Patient in charge, the slow case (qm 25 deg, 1.6 rad/s): the friction the patient feels.
  const std::vector<std::string> slow = {"--mode", "patient",     "--qm",
                                         "25",     "--omega-max", "3.6364"};
  auto slow_without = slow;
  slow_without.emplace_back("--without-calibration");
  const double with = run(slow)["peak_qh_free_nm"].get<double>();
  const double without = run(slow_without)["peak_qh_free_nm"].get<double>();
  // 0.553 N m without, 0.366 N m with (the Coulomb friction at the reversals, not yet
  // anticipated: docs/control.md).
  EXPECT_LT(with, 0.7 * without) << "with " << with << " N m, without " << without << " N m";
  EXPECT_LT(with, 0.4);
}

// #20 part 4, transparency that survives a wrong model: the heavier arm (30 % heavier, its centre
// of mass 20 % further out, friction x 1.5) in patient in charge, the paper's sweep to 6 rad/s at
// qm 44 deg and the slow case (qm 25 deg, 1.6 rad/s), without calibration, after it, and after it
// with the friction observer (docs/control.md). Measured: fast 0.718 / 0.357 / 0.148 N m, slow
// 0.573 / 0.358 / 0.095 N m: the 0.15 N m target is met in both.
TEST_F(CalibrateCommand, TheFrictionObserverLowersThePeakInteractionTorqueAfterCalibration) {
  ASSERT_EQ(calibrate(kHeavierArm).exit_code, 0);
  const auto peak = [&](const char* qm, const char* omega, std::vector<std::string> extra) {
    std::vector<std::string> args = {"--mode", "patient",          "--qm", qm, "--omega-max",
                                     omega,    "--velocity-limit", "6.5"};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto j = run(args);
    EXPECT_EQ(j["faults"].get<int>(), 0) << j.dump(2);
    return j["peak_qh_free_nm"].get<double>();
  };
  for (const auto& [qm, omega] : {std::tuple{"44", "6"}, {"25", "3.6364"}}) {
    const double without = peak(qm, omega, {"--without-calibration"});
    const double calibrated = peak(qm, omega, {});
    const double observed = peak(qm, omega, {"--friction-observer", "on"});
    EXPECT_LT(calibrated, 0.7 * without) << qm << " deg: " << calibrated << " / " << without;
    EXPECT_LT(observed, 0.7 * calibrated) << qm << " deg: " << observed << " / " << calibrated;
    EXPECT_LE(observed, 0.15) << qm << " deg";
  }
}

// #20 part 5, robot in charge across the joint's free range (190..280 deg), the paper's sweep to
// 6 rad/s with qm 15 deg kept inside it. With the profile's arm: RMS 0.013 deg, peak 0.03 deg,
// Qm within the motor's continuous 0.434 N m everywhere. With the heavier arm after its
// calibration: RMS <= 0.04 deg, peak <= 0.42 deg from 206 to 264 deg; from 250 deg up it needs
// more than the bundles' 600 kPa and sags at the start, which the enable ramp catches
// (docs/control.md). The 0.51 deg once measured at q0 200 deg came from a sweep that ran into the
// lower soft wall (185 < 190 deg).
TEST_F(CalibrateCommand, RobotInChargeTracksAcrossTheFreeRange) {
  // The targets: RMS <= 0.1 deg and peak <= 0.5 deg, and the arm tracked at all.
  const auto expectTracked = [](const nlohmann::json& j, const char* q0) {
    EXPECT_LE(j["rms_tracking_error_deg"].get<double>(), 0.1) << q0;
    EXPECT_GT(j["rms_tracking_error_deg"].get<double>(), 0.0) << q0 << ": tracked at all";
    EXPECT_LE(j["peak_tracking_error_deg"].get<double>(), 0.5) << q0;
    EXPECT_EQ(j["faults"].get<int>(), 0) << q0;
  };
  for (const char* q0 : {"206", "235", "264"}) {
    const auto r = runProcess({HYBRIDARM_CLI, "run", "--mode", "robot", "--duration", "7",
                               "--velocity-limit", "6.5", "--q0", q0, "--qm", "15", "--json"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    expectTracked(j, q0);
    EXPECT_LE(j["peak_motor_torque_nm"].get<double>(), 0.434) << q0;
  }
  ASSERT_EQ(calibrate(kHeavierArm).exit_code, 0);
  for (const char* q0 : {"206", "235", "250", "264"}) {
    const auto j = run({"--mode", "robot", "--velocity-limit", "6.5", "--q0", q0, "--qm", "15"});
    expectTracked(j, q0);
    // The motor within its peak everywhere and its continuous rating in RMS. Its peak passes
    // the continuous 0.434 N m in the sweep's last second (8.4 rad/s^2 of the heavier arm's
    // inertia, some 9 N m at 1 Hz, which the muscles cannot follow), and from 250 deg up where
    // 600 kPa cannot carry the arm's weight (docs/control.md).
    EXPECT_LE(j["peak_motor_torque_nm"].get<double>(), 0.787) << q0;
    EXPECT_LE(j["rms_motor_torque_nm"].get<double>(), 0.434) << q0;
  }
}

TEST_F(CalibrateCommand, ARangeTooSmallOrOutsideTheFreeRangeIsRefusedAndNothingStored) {
  auto r = calibrate({"--range", "230..240"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("spans 10.0 deg"), std::string::npos) << r.err;
  r = calibrate({"--range", "170..230"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("leaves the joint's free range"), std::string::npos) << r.err;
  r = calibrate({"--range", "260..210"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("from the lower angle up"), std::string::npos) << r.err;
  r = calibrate({"--range", "wide"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("lower..upper"), std::string::npos) << r.err;
  // Nothing ran: the next session of the patient has no calibration.
  EXPECT_TRUE(run({"--mode", "patient", "--duration", "1"})["arm_calibration"].is_null());
}

TEST_F(CalibrateCommand, APatientCodeIsRequired) {
  const auto r = runProcess({HYBRIDARM_CLI, "calibrate", "--db", db_});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--patient-code is required"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace hybridarm
