// The settings panel refuses what the controller would refuse, with the controller's sentence
// beside the field, and shows only the settings of the selected mode (issue #6).
#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QPushButton>
#include <QRadioButton>
#include <QSignalSpy>
#include <QtTest>

#include <cmath>
#include <numbers>

#include "core/control/trajectory.h"
#include "core/profile/device_profile.h"
#include "ui/field_row.h"
#include "ui/mode_panel.h"
#include "ui/parameters_panel.h"

namespace hybridarm::ui {

class ParametersPanelTest : public QObject {
  Q_OBJECT

 private slots:
  void stiffnessAboveThePatientModeLimitIsRefusedWithTheReason();
  void aTrajectoryBeyondTheJointRangeIsRefusedAtTheAmplitude();
  void eachModeShowsOnlyItsSettings();
  void balanceGravityShowsThePressuresItComputes();
  void applyEmitsTheSettingsAndThenShowsThemInForce();
  void theMotionStartsAndEndsAtRest();
  void theFrictionObserverIsASettingWhereThePatientLeads();

 private:
  core::DeviceProfile profile_ = core::defaultProfile();
  [[nodiscard]] const core::JointProfile& joint() const { return *profile_.findJoint("J2"); }
};

void ParametersPanelTest::stiffnessAboveThePatientModeLimitIsRefusedWithTheReason() {
  ParametersPanel panel(joint(), profile_.gravity_m_s2);
  panel.show();
  QVERIFY(!panel.applyButton()->isEnabled());  // nothing changed yet
  panel.stiffnessField()->spin()->setValue(20.0);
  QVERIFY(panel.stiffnessField()->hasError());
  QVERIFY2(panel.stiffnessField()->error().contains(
               QStringLiteral("stiffness Kd = 20 is outside the allowed range [0, 5]")),
           qPrintable(panel.stiffnessField()->error()));
  QVERIFY(!panel.applyButton()->isEnabled());
  QSignalSpy applied(&panel, &ParametersPanel::applyRequested);
  panel.requestApply();
  QCOMPARE(applied.count(), 0);
  panel.stiffnessField()->spin()->setValue(4.0);
  QVERIFY(!panel.stiffnessField()->hasError());
  QVERIFY(panel.applyButton()->isEnabled());
}

void ParametersPanelTest::aTrajectoryBeyondTheJointRangeIsRefusedAtTheAmplitude() {
  ParametersPanel panel(joint(), profile_.gravity_m_s2);
  panel.setMode(core::ControlMode::kRobotInCharge);
  panel.centreField()->spin()->setValue(280.0);  // 280 + 30 = 310 deg > 290 deg, the joint's end
  QVERIFY(panel.amplitudeField()->hasError());
  QVERIFY2(panel.amplitudeField()->error().contains(QStringLiteral("highest angle q0 + qm")),
           qPrintable(panel.amplitudeField()->error()));
  QVERIFY(!panel.applyButton()->isEnabled());
  // The spin boxes themselves are range-limited: the centre cannot leave the joint's range.
  panel.centreField()->spin()->setValue(400.0);
  QCOMPARE(panel.centreField()->value(), 290.0);
}

void ParametersPanelTest::eachModeShowsOnlyItsSettings() {
  ParametersPanel panel(joint(), profile_.gravity_m_s2);
  panel.show();
  QVERIFY(QTest::qWaitForWindowExposed(&panel));
  panel.setMode(core::ControlMode::kPatientInCharge);
  QVERIFY(!panel.amplitudeField()->isVisible());
  QVERIFY(panel.centreField()->isVisible());
  panel.setMode(core::ControlMode::kRobotInCharge);
  QVERIFY(panel.amplitudeField()->isVisible());
  // Each mode keeps its own settings: robot Kd 300 by default, patient 0.
  QCOMPARE(panel.stiffnessField()->value(), 300.0);
  panel.setMode(core::ControlMode::kPatientInCharge);
  QCOMPARE(panel.stiffnessField()->value(), 0.0);
  ModePanel modes;
  for (const auto m : {core::ControlMode::kPatientInCharge, core::ControlMode::kRobotInCharge,
                       core::ControlMode::kAssistResist}) {
    QVERIFY(!ModePanel::explanation(m).isEmpty());
  }
  QSignalSpy selected(&modes, &ModePanel::modeSelected);
  modes.button(core::ControlMode::kAssistResist)->click();
  QCOMPARE(selected.count(), 1);
}

void ParametersPanelTest::balanceGravityShowsThePressuresItComputes() {
  ParametersPanel panel(joint(), profile_.gravity_m_s2);
  panel.show();
  QVERIFY(QTest::qWaitForWindowExposed(&panel));
  panel.pneumaticBox()->setCurrentIndex(
      panel.pneumaticBox()->findData(static_cast<int>(core::PneumaticMode::kGravityBalance)));
  QVERIFY(panel.balanceLabel()->isVisible());
  QVERIFY2(panel.balanceLabel()->text().contains(QStringLiteral("pa = ")) &&
               panel.balanceLabel()->text().contains(QStringLiteral("kPa")),
           qPrintable(panel.balanceLabel()->text()));
  QVERIFY(!panel.paField()->isVisible());
  panel.pneumaticBox()->setCurrentIndex(
      panel.pneumaticBox()->findData(static_cast<int>(core::PneumaticMode::kFixed)));
  QVERIFY(panel.paField()->isVisible());
  QCOMPARE(panel.config().pneumatic.mode, core::PneumaticMode::kFixed);
}

void ParametersPanelTest::applyEmitsTheSettingsAndThenShowsThemInForce() {
  ParametersPanel panel(joint(), profile_.gravity_m_s2);
  panel.setMode(core::ControlMode::kAssistResist);
  panel.stiffnessField()->spin()->setValue(35.0);
  QSignalSpy applied(&panel, &ParametersPanel::applyRequested);
  QTest::mouseClick(panel.applyButton(), Qt::LeftButton);
  QCOMPARE(applied.count(), 1);
  const auto config = applied.front().front().value<core::ControllerConfig>();
  QCOMPARE(config.mode, core::ControlMode::kAssistResist);
  QCOMPARE(config.stiffness_nm_per_rad, 35.0);
  panel.setApplied(config);
  QVERIFY(!panel.pending());
  QVERIFY(!panel.applyButton()->isEnabled());
}

// A harmonic of whole periods would end at q0 at full speed and start with it: the panel's motion
// fades in over its first period and out over one more, so it starts and ends at rest.
void ParametersPanelTest::theMotionStartsAndEndsAtRest() {
  ParametersPanel panel(joint(), profile_.gravity_m_s2);
  panel.setMode(core::ControlMode::kRobotInCharge);
  const core::TrajectorySpec t = panel.config().trajectory;
  QCOMPARE(t.kind, core::TrajectoryKind::kHarmonic);
  const double period_s = 2.0 * std::numbers::pi / t.omega_start_rad_s;  // 4 s at 0.25 Hz
  QCOMPARE(t.fade_in_s, period_s);
  QCOMPARE(t.fade_out_s, period_s);
  const core::TrajectorySample start = core::evaluateTrajectory(t, 0.0);
  const core::TrajectorySample end = core::evaluateTrajectory(t, core::trajectoryEndS(t));
  QCOMPARE(start.qd_rad_s, 0.0);
  QVERIFY(end.finished);
  QCOMPARE(end.q_rad, t.q0_rad);
  // Just before the end the motion has all but stopped (it would be qm w = 0.82 rad/s).
  QVERIFY(std::abs(core::evaluateTrajectory(t, core::trajectoryEndS(t) - 0.01).qd_rad_s) < 1e-3);
}

// #20: the friction observer (ControllerConfig::observe_friction) is offered where the patient
// leads, off by default, and applied like any setting; robot in charge leads on its plan.
void ParametersPanelTest::theFrictionObserverIsASettingWhereThePatientLeads() {
  ParametersPanel panel(joint(), profile_.gravity_m_s2);
  panel.show();
  QVERIFY(QTest::qWaitForWindowExposed(&panel));
  panel.setMode(core::ControlMode::kPatientInCharge);
  QVERIFY(panel.frictionObserverBox()->isVisible());
  QVERIFY(!panel.config().observe_friction);
  QVERIFY(!panel.pending());
  panel.frictionObserverBox()->setChecked(true);
  QVERIFY(panel.config().observe_friction);
  QVERIFY(panel.pending());
  QSignalSpy applied(&panel, &ParametersPanel::applyRequested);
  panel.applyButton()->click();
  QCOMPARE(applied.count(), 1);
  QVERIFY(applied.at(0).at(0).value<core::ControllerConfig>().observe_friction);
  const QString artifacts = QStringLiteral(HYBRIDARM_TEST_ARTIFACTS);
  QVERIFY(QDir().mkpath(artifacts));
  QVERIFY(panel.grab().save(artifacts + QStringLiteral("/parameters-patient-in-charge.png")));
  panel.setMode(core::ControlMode::kRobotInCharge);
  QVERIFY(!panel.frictionObserverBox()->isVisible());
  QVERIFY(!panel.config().observe_friction);
}

}  // namespace hybridarm::ui

QTEST_MAIN(hybridarm::ui::ParametersPanelTest)
#include "parameters_panel_test.moc"
