// The main window's part in the safety of a session (#16), on the real application wiring
// (app/gui GuiApp), offscreen: the profile in force shown with its hash, a newly chosen profile
// made the default only when the therapist confirms it, the settings' ranges from the profile's
// ratings (and the core's refusal beyond them), and closing the window: nothing asked when no
// session runs; during a session, the stop ramp, the safe frame and the record closed as stopped.
#include <QApplication>
#include <QCheckBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFile>
#include <QLabel>
#include <QMessageBox>
#include <QPushButton>
#include <QSettings>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTimer>
#include <QtTest>

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "app/gui/gui_app.h"
#include "core/session/session_record.h"
#include "core/store/session_review.h"
#include "tests/ui/session_driver.h"
#include "ui/calibration_dialog.h"
#include "ui/field_row.h"
#include "ui/parameters_panel.h"
#include "ui/session_bar.h"
#include "ui/session_limits_dialog.h"
#include "ui/simulated_arm_dialog.h"
#include "ui/therapy_page.h"

namespace hybridarm::ui {

namespace {

/// Clicks the button called `button` of the first modal dialog that opens, from inside its loop;
/// counts the dialogs it saw.
class ModalAnswerer {
 public:
  explicit ModalAnswerer(QString button) : button_(std::move(button)) {
    timer_.setInterval(10);
    QObject::connect(&timer_, &QTimer::timeout, [this] {
      QWidget* modal = QApplication::activeModalWidget();
      if (modal == nullptr) return;
      ++seen_;
      if (auto* b = modal->findChild<QPushButton*>(button_)) {
        b->click();
      } else if (auto* box = qobject_cast<QMessageBox*>(modal)) {
        box->button(button_ == QLatin1String("yes") ? QMessageBox::Yes : QMessageBox::Cancel)
            ->click();
      }
      timer_.stop();
    });
    timer_.start();
  }
  [[nodiscard]] int seen() const noexcept { return seen_; }

 private:
  QString button_;
  QTimer timer_;
  int seen_ = 0;
};

/// The application quits when its last window closes: none is left visible.
bool applicationWouldQuit() {
  if (!QGuiApplication::quitOnLastWindowClosed()) return false;
  const QWidgetList windows = QApplication::topLevelWidgets();
  return std::none_of(windows.begin(), windows.end(), [](QWidget* w) { return w->isVisible(); });
}

/// Shows `w`, saves its picture as test-artifacts/NAME (for a look at what the user sees), hides
/// it.
bool showAndSave(QWidget& w, const char* name) {
  w.show();
  if (!QTest::qWaitForWindowExposed(&w)) return false;
  const QString artifacts = QStringLiteral(HYBRIDARM_TEST_ARTIFACTS);
  const bool saved = QDir().mkpath(artifacts) &&
                     w.grab().save(artifacts + QLatin1Char('/') + QString::fromLatin1(name));
  w.hide();
  return saved;
}

}  // namespace

class MainWindowTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase();
  void theProfileInForceIsShownWithItsHash();
  void aChosenProfileBecomesTheDefaultOnlyWhenConfirmed();
  void theSettingsRangesComeFromTheProfile();
  void theSimulatedArmIsTheDialogsAndTheRecordKeepsIt();
  void theSessionsLimitsAreTheDialogsAndTheRecordKeepsThem();
  void aCalibratedPatientsSessionRunsWithHalfTheArmSupported();
  void closingTheWindowWithNothingRunningAsksNothing();
  void closingTheWindowDuringASessionStopsItAndClosesTheRecord();
  void cleanupTestCase();

 private:
  QString writeNarrowProfile();

  QTemporaryDir dir_;
  QString db_;
  std::unique_ptr<app::GuiApp> gui_;
  std::unique_ptr<testing::SessionDriver> driver_;
};

void MainWindowTest::initTestCase() {
  QStandardPaths::setTestModeEnabled(true);  // QSettings away from the user's own
  QCoreApplication::setOrganizationName(QStringLiteral("HybridArmTest"));
  QCoreApplication::setApplicationName(QStringLiteral("hybridarm-main-window-test"));
  QSettings().remove(QStringLiteral("device/profile"));
  QVERIFY(dir_.isValid());
  ProfileChoice profile{core::defaultProfile(), QStringLiteral("built-in paper-j2"),
                        std::string(core::defaultProfileText())};
  db_ = dir_.filePath(QStringLiteral("sessions.sqlite"));
  gui_ = std::make_unique<app::GuiApp>(std::move(profile), db_.toStdString());
  QVERIFY2(gui_->database().available(), qPrintable(gui_->database().error()));
  driver_ = std::make_unique<testing::SessionDriver>(*gui_);
  gui_->window().resize(1440, 900);
  gui_->window().show();
  QVERIFY(QTest::qWaitForWindowExposed(&gui_->window()));
}

void MainWindowTest::cleanupTestCase() {
  driver_.reset();
  gui_.reset();
}

/// paper-j2 with another name, bundles rated 500 and 400 kPa, a 200..270 deg range, a velocity
/// rating of 60 deg/s and the controller rated 200 N m/rad, 15 N m s/rad, 8 rad/s.
QString MainWindowTest::writeNarrowProfile() {
  auto j = nlohmann::json::parse(core::defaultProfileText());
  j["name"] = "narrow-test";
  j["safety"]["velocity_limit_max_deg_s"] = 60.0;
  j["safety"]["stiffness_max_nm_per_rad"] = 200.0;
  j["safety"]["damping_max_nms_per_rad"] = 15.0;
  j["safety"]["frequency_max_rad_s"] = 8.0;
  auto& joint = j["joints"][0];
  joint["bundle_a"]["max_pressure_kpa"] = 500.0;
  joint["bundle_b"]["max_pressure_kpa"] = 400.0;
  joint["geometry"]["range_min_deg"] = 200.0;
  joint["geometry"]["range_max_deg"] = 270.0;
  const QString path = dir_.filePath(QStringLiteral("narrow.json"));
  QFile f(path);
  if (!f.open(QIODevice::WriteOnly)) return {};
  f.write(QByteArray::fromStdString(j.dump(2)));
  return path;
}

void MainWindowTest::theProfileInForceIsShownWithItsHash() {
  const QLabel* label = gui_->window().sessionBar()->profileLabel();
  // The hash the session record keeps (core::profileSha256 of the profile's text).
  const QString sha =
      QString::fromStdString(core::profileSha256(std::string(core::defaultProfileText())));
  QCOMPARE(sha.size(), 64);
  QVERIFY2(label->text().contains(QStringLiteral("paper-j2")), qPrintable(label->text()));
  QVERIFY2(label->text().contains(sha.left(12)), qPrintable(label->text()));
  QVERIFY2(label->toolTip().contains(sha), qPrintable(label->toolTip()));
}

void MainWindowTest::aChosenProfileBecomesTheDefaultOnlyWhenConfirmed() {
  MainWindow& w = gui_->window();
  const QString path = writeNarrowProfile();
  QVERIFY(!path.isEmpty());
  QFile f(path);
  QVERIFY(f.open(QIODevice::ReadOnly));
  const QString sha = QString::fromStdString(core::profileSha256(f.readAll().toStdString()));
  {
    ModalAnswerer cancel(QStringLiteral("cancel"));
    QVERIFY(w.offerProfile(path) == ProfileOffer::kCancelled);
    QCOMPARE(cancel.seen(), 1);
  }
  QCOMPARE(gui_->controller().profile().profile.name, std::string("paper-j2"));
  {
    ModalAnswerer once(QStringLiteral("useOnce"));
    QVERIFY(w.offerProfile(path) == ProfileOffer::kInForce);
    QCOMPARE(once.seen(), 1);
  }
  QCOMPARE(gui_->controller().profile().profile.name, std::string("narrow-test"));
  QVERIFY(!QSettings().contains(QStringLiteral("device/profile")));  // in force, not the default
  const QLabel* label = w.sessionBar()->profileLabel();
  QVERIFY2(label->text().contains(QStringLiteral("narrow-test")), qPrintable(label->text()));
  QVERIFY2(label->text().contains(sha.left(12)), qPrintable(label->text()));
  {
    ModalAnswerer as_default(QStringLiteral("makeDefault"));
    QVERIFY(w.offerProfile(path) == ProfileOffer::kDefault);
    QCOMPARE(as_default.seen(), 1);
  }
  QCOMPARE(QSettings().value(QStringLiteral("device/profile")).toString(), path);
}

void MainWindowTest::theSettingsRangesComeFromTheProfile() {
  // The narrow profile is in force (the test before).
  QCOMPARE(gui_->controller().profile().profile.name, std::string("narrow-test"));
  ParametersPanel* params = gui_->window().therapyPage()->parametersPanel();
  QCOMPARE(params->paField()->spin()->maximum(), 500.0);
  QCOMPARE(params->pbField()->spin()->maximum(), 400.0);
  QCOMPARE(params->centreField()->spin()->minimum(), 200.0);
  QCOMPARE(params->centreField()->spin()->maximum(), 270.0);
  QCOMPARE(params->amplitudeField()->spin()->maximum(), 35.0);  // half the 70 deg range
  // Kd, Bd and the frequency by the profile's ratings (200 N m/rad, 15 N m s/rad, 8 rad/s).
  QCOMPARE(params->stiffnessField()->spin()->maximum(), 200.0);
  QCOMPARE(params->dampingField()->spin()->maximum(), 15.0);
  QCOMPARE(params->frequencyField()->spin()->maximum(),
           std::round(800.0 / (2.0 * 3.14159265358979323846)) / 100.0);
  // The core refuses what the widgets cannot show: a motion faster than the profile's 60 deg/s.
  QCOMPARE(gui_->controller().velocityLimitRadS(), 60.0 * 3.14159265358979323846 / 180.0);
  core::ControllerConfig fast = params->config();
  fast.mode = core::ControlMode::kRobotInCharge;
  fast.stiffness_nm_per_rad = 50.0;
  fast.trajectory.kind = core::TrajectoryKind::kHarmonic;
  fast.trajectory.q0_rad = 235.0 * 3.14159265358979323846 / 180.0;
  fast.trajectory.qm_rad = 20.0 * 3.14159265358979323846 / 180.0;
  fast.trajectory.omega_start_rad_s = 2.0 * 3.14159265358979323846 * 1.0;  // 2.19 rad/s peak
  const auto why = gui_->controller().check(fast);
  QVERIFY(why.has_value());
  QVERIFY2(why->contains(QStringLiteral("exceeds the supervisor's joint-velocity limit")),
           qPrintable(*why));
  fast.trajectory.omega_start_rad_s = 2.0 * 3.14159265358979323846 * 0.25;  // 0.55 rad/s peak
  const auto ok = gui_->controller().check(fast);
  QVERIFY2(!ok.has_value(), qPrintable(ok.value_or(QString())));
  // ... and the panel shows that refusal at the frequency, with Apply disabled.
  params->setMode(core::ControlMode::kRobotInCharge);
  params->centreField()->spin()->setValue(235.0);
  params->amplitudeField()->spin()->setValue(20.0);
  params->frequencyField()->spin()->setValue(1.0);
  QVERIFY2(params->frequencyField()->error().contains(QStringLiteral("joint-velocity limit")),
           qPrintable(params->refusal()));
  QVERIFY(!params->applyButton()->isEnabled());
  params->frequencyField()->spin()->setValue(0.25);
  QVERIFY2(!params->frequencyField()->hasError(), qPrintable(params->refusal()));
  // Back to the built-in profile for the sessions below.
  ProfileChoice builtin{core::defaultProfile(), QStringLiteral("built-in paper-j2"),
                        std::string(core::defaultProfileText())};
  QVERIFY(!gui_->controller().setProfile(std::move(builtin)).has_value());
  QCOMPARE(params->paField()->spin()->maximum(), 600.0);
}

// #20: the arm the simulation carries is set in its dialog, starts at the profile's own, and is
// what the session's record says the plant ran with.
void MainWindowTest::theSimulatedArmIsTheDialogsAndTheRecordKeepsIt() {
  MainWindow& w = gui_->window();
  SessionController& c = gui_->controller();
  const core::JointProfile& joint = c.profile().profile.drivenJoint();
  SimulatedArmDialog dialog(joint, w.plantTruth(), &w);
  // The profile's arm: 4.354 - 0.882 = 3.472 kg, 0.299 m out; nothing differs yet.
  QCOMPARE(dialog.massBox()->value(), 3.472);
  QCOMPARE(dialog.comBox()->value(), 0.299);
  QCOMPARE(dialog.frictionBox()->value(), 1.0);
  QVERIFY(!dialog.truth().any());
  dialog.massBox()->setValue(4.5);
  dialog.frictionBox()->setValue(1.5);
  QVERIFY(showAndSave(dialog, "simulated-arm-dialog.png"));
  const core::PlantTruth truth = dialog.truth();
  QVERIFY(truth.arm_mass_kg && *truth.arm_mass_kg == 4.5);
  QVERIFY(!truth.arm_com_m);
  QVERIFY(truth.friction_scale && *truth.friction_scale == 1.5);
  w.setPlantTruth(truth);

  const auto why = gui_->startDemoSession(QStringLiteral("P-ARM"), QStringLiteral("Therapist"));
  QVERIFY2(!why.has_value(), qPrintable(why.value_or(QString())));
  const std::int64_t id = c.sessionId();
  QVERIFY(driver_->driveToRunning());
  QVERIFY(driver_->runFor(0.5));
  c.stop();
  QVERIFY(driver_->waitForPhase(SessionPhase::kIdle));
  w.setPlantTruth({});

  auto review = core::SessionReview::open(db_.toStdString());
  const auto params = nlohmann::json::parse(review->session(id).parameters_json);
  const auto& recorded = params["device"]["plant_truth"];
  QCOMPARE(recorded["arm_mass_kg"].get<double>(), 4.5);
  QCOMPARE(recorded["coulomb_friction_nm"].get<double>(), 1.5 * 0.36);
  QVERIFY(recorded["differs_from_profile"] == (nlohmann::json{"arm_mass_kg", "friction_scale"}));
}

// #16: the GUI sets a session's own velocity limit and interaction threshold (Session > Safety
// limits...), never above the profile's ceilings, and the record keeps the limits in force.
void MainWindowTest::theSessionsLimitsAreTheDialogsAndTheRecordKeepsThem() {
  MainWindow& w = gui_->window();
  SessionController& c = gui_->controller();
  const core::DeviceProfile& profile = c.profile().profile;
  SessionLimitsDialog dialog(profile, c.sessionLimits(), &w);
  // The built-in profile (back in force since the simulated-arm test) is rated 400 deg/s and
  // limits a session to 180 deg/s (pi rad/s) by default; its reflex yields at 6 N m.
  QCOMPARE(profile.name, std::string("paper-j2"));
  QCOMPARE(dialog.velocityBox()->maximum(), 400.0);
  QCOMPARE(dialog.velocityBox()->value(), 180.0);
  QCOMPARE(dialog.interactionBox()->maximum(), 6.0);
  QCOMPARE(dialog.interactionBox()->value(), 6.0);
  QVERIFY(!dialog.overrides().velocity_limit_rad_s && !dialog.overrides().interaction_yield_nm);
  dialog.velocityBox()->setValue(150.0);
  dialog.interactionBox()->setValue(4.0);
  QVERIFY(showAndSave(dialog, "session-limits-dialog.png"));
  const core::SafetyOverrides limits = dialog.overrides();
  QVERIFY(!c.setSessionLimits(limits).has_value());
  const double limit_rad_s = 150.0 * 3.14159265358979323846 / 180.0;
  QVERIFY(std::abs(c.velocityLimitRadS() - limit_rad_s) < 1e-12);
  // The controller (the core) refuses beyond the ceiling too, and keeps what it had.
  core::SafetyOverrides high;
  high.interaction_yield_nm = 9.0;
  const auto refused = c.setSessionLimits(high);
  QVERIFY(refused.has_value());
  QVERIFY2(refused->contains(QStringLiteral("interaction_yield_nm")), qPrintable(*refused));
  QCOMPARE(c.sessionLimits().interaction_yield_nm.value_or(0.0), 4.0);

  const auto why = gui_->startDemoSession(QStringLiteral("P-LIMITS"), QStringLiteral("Therapist"));
  QVERIFY2(!why.has_value(), qPrintable(why.value_or(QString())));
  const std::int64_t id = c.sessionId();
  QVERIFY2(c.setSessionLimits({}).has_value(), "not during a session");
  QVERIFY(driver_->driveToRunning());
  QVERIFY(driver_->runFor(0.3));
  c.stop();
  QVERIFY(driver_->waitForPhase(SessionPhase::kIdle));
  QVERIFY(!c.setSessionLimits({}).has_value());

  auto review = core::SessionReview::open(db_.toStdString());
  const auto recorded = nlohmann::json::parse(review->session(id).safety_limits_json);
  QVERIFY(std::abs(recorded["velocity"]["limit_rad_s"].get<double>() - limit_rad_s) < 1e-12);
  QCOMPARE(recorded["interaction"]["yield_nm"].get<double>(), 4.0);
}

// #20: the GUI calibrates a simulated patient whose arm the profile does not know (30 % heavier,
// its centre of mass 20 % further out, the friction x 1.5), stores the fit, and the patient's
// next session runs with 50 % arm-weight support on the calibrated arm.
void MainWindowTest::aCalibratedPatientsSessionRunsWithHalfTheArmSupported() {
  MainWindow& w = gui_->window();
  SessionController& c = gui_->controller();
  CalibrationDialog dialog(c.profile().profile, &w);
  QCOMPARE(dialog.lowerBox()->value(), 210.0);
  QCOMPARE(dialog.upperBox()->value(), 260.0);
  QVERIFY(dialog.problem().isEmpty());
  dialog.upperBox()->setValue(220.0);  // 10 deg: too little to tell weight from friction
  QVERIFY2(dialog.problem().contains(QStringLiteral("spans 10.0 deg")),
           qPrintable(dialog.problem()));
  dialog.upperBox()->setValue(260.0);
  QVERIFY(showAndSave(dialog, "calibration-dialog.png"));

  core::PlantTruth heavy;
  heavy.arm_mass_kg = 4.514;
  heavy.arm_com_m = 0.3592;
  heavy.friction_scale = 1.5;
  w.setPlantTruth(heavy);
  core::PatientInfo info;
  info.code = "P-CAL";
  QString error;
  QVERIFY2(gui_->database().createPatient(info, &error).has_value(), qPrintable(error));
  SessionBar* bar = w.sessionBar();
  bar->reloadPatients();
  bar->selectPatient(QStringLiteral("P-CAL"));
  bar->setTherapist(QStringLiteral("Therapist"));
  QSignalSpy finished(&c, &SessionController::calibrationFinished);
  // A start the moment the motion ends (the fit is still running) is refused, so that no session
  // runs on the arm model the calibration is about to replace.
  std::optional<QString> early_start;
  bool fitting_when_ended = false;
  const auto ended = connect(&c, &SessionController::sessionEnded, this, [&] {
    fitting_when_ended = c.fittingCalibration();
    early_start = w.startFromPanels();
  });
  const auto why = w.startCalibration(dialog.range());
  QVERIFY2(!why.has_value(), qPrintable(why.value_or(QString())));
  QVERIFY(c.calibrating());
  const std::int64_t calibration_session = c.sessionId();
  QVERIFY(finished.wait(60000));  // the motion's 9 s on the wall clock
  const QString text = finished.at(0).at(0).toString();
  QVERIFY2(finished.at(0).at(1).toBool(), qPrintable(text));
  QVERIFY2(text.contains(QStringLiteral("Stored as calibration")), qPrintable(text));
  QVERIFY(!c.sessionOpen());
  disconnect(ended);
  QVERIFY(fitting_when_ended);
  QVERIFY(early_start.has_value());
  QVERIFY2(early_start->contains(QStringLiteral("still being fitted")), qPrintable(*early_start));
  QVERIFY(!c.fittingCalibration());

  // The patient's next session: patient in charge, half the (calibrated) arm's weight carried.
  ParametersPanel* params = w.therapyPage()->parametersPanel();
  params->setMode(core::ControlMode::kPatientInCharge);
  params->supportField()->spin()->setValue(50.0);
  QCOMPARE(params->config().arm_support, 0.5);
  params->frictionObserverBox()->setChecked(true);  // the friction observer too (#20 part 4)
  const auto started = w.startFromPanels();
  QVERIFY2(!started.has_value(), qPrintable(started.value_or(QString())));
  const std::int64_t id = c.sessionId();
  QVERIFY(driver_->driveToRunning());
  QVERIFY(driver_->runFor(0.5));
  c.stop();
  QVERIFY(driver_->waitForPhase(SessionPhase::kIdle));
  w.setPlantTruth({});
  params->supportField()->spin()->setValue(0.0);
  params->frictionObserverBox()->setChecked(false);

  auto review = core::SessionReview::open(db_.toStdString());
  const auto params_json = nlohmann::json::parse(review->session(id).parameters_json);
  QVERIFY2(params_json["arm_calibration"].is_object(), params_json.dump().c_str());
  QCOMPARE(params_json["arm_calibration"]["session_id"].get<std::int64_t>(), calibration_session);
  QCOMPARE(params_json["controller"]["controller.arm_support"].get<double>(), 0.5);
  QVERIFY(params_json["controller"]["controller.observe_friction"].get<bool>());
  // The calibration's own record: the relaxed arm, the profile's model, the motion completed.
  const auto cal = review->session(calibration_session);
  QVERIFY(cal.summary.end_reason == core::EndReason::kCompleted);
  const auto cal_json = nlohmann::json::parse(cal.parameters_json);
  QVERIFY(cal_json["arm_calibration"].is_null());
  QVERIFY(cal_json["controller"]["controller.load_adaptation_s"].get<double>() > 0.0);
}

void MainWindowTest::closingTheWindowWithNothingRunningAsksNothing() {
  MainWindow& w = gui_->window();
  QVERIFY(!gui_->controller().sessionOpen());
  ModalAnswerer watch(QStringLiteral("cancel"));  // would answer a question, and count it
  QVERIFY(w.close());
  QCOMPARE(watch.seen(), 0);
  QVERIFY(applicationWouldQuit());
  w.show();
  QVERIFY(QTest::qWaitForWindowExposed(&w));
}

void MainWindowTest::closingTheWindowDuringASessionStopsItAndClosesTheRecord() {
  MainWindow& w = gui_->window();
  SessionController& c = gui_->controller();
  const auto why = gui_->startDemoSession(QStringLiteral("P-CLOSE"), QStringLiteral("Therapist"));
  QVERIFY2(!why.has_value(), qPrintable(why.value_or(QString())));
  QVERIFY(driver_->driveToRunning());
  QVERIFY(driver_->runFor(1.0));
  // Mid-session, the session's handler refuses a motion beyond the velocity limit (#16).
  core::ControllerConfig fast = c.appliedConfig();
  fast.mode = core::ControlMode::kRobotInCharge;
  fast.trajectory.kind = core::TrajectoryKind::kHarmonic;
  fast.trajectory.q0_rad = 235.0 * 3.14159265358979323846 / 180.0;
  fast.trajectory.qm_rad = 30.0 * 3.14159265358979323846 / 180.0;
  fast.trajectory.omega_start_rad_s = 11.0;  // 5.8 rad/s peak, against pi
  const auto refused = c.apply(fast);
  QVERIFY(refused.has_value());
  QVERIFY2(refused->contains(QStringLiteral("joint-velocity limit")), qPrintable(*refused));
  const std::int64_t id = c.sessionId();

  bool ramped = false;
  const auto watch = connect(&c, &SessionController::phaseChanged, this,
                             [&ramped](SessionPhase p) { ramped |= p == SessionPhase::kStopping; });
  {
    ModalAnswerer yes(QStringLiteral("yes"));
    QVERIFY(!w.close());  // not yet: the motor ramps down first
    QCOMPARE(yes.seen(), 1);
  }
  QTRY_VERIFY_WITH_TIMEOUT(!w.isVisible(), 10000);
  QVERIFY(!c.sessionOpen());
  QVERIFY(applicationWouldQuit());
  disconnect(watch);
  QVERIFY2(ramped, "the session ended without the stop ramp");

  auto review = core::SessionReview::open(db_.toStdString());
  const core::SessionDetails d = review->session(id);
  QVERIFY(d.summary.end_reason.has_value());
  QVERIFY(*d.summary.end_reason == core::EndReason::kStopped);
  QVERIFY(d.summary.samples_written > 1000);
  // The window showed the hash this record keeps.
  QVERIFY(!d.profile_sha256.empty());
  QVERIFY(
      w.sessionBar()->profileLabel()->toolTip().contains(QString::fromStdString(d.profile_sha256)));
  const std::vector<std::string> channels{"J2.cmd.enable"};
  const core::RawSeries raw = review->loadRaw(id, channels);
  QVERIFY(!raw.t_ns.empty());
  QCOMPARE(raw.channels.front().words.back(), std::uint64_t{0});  // the safe frame, last
}

}  // namespace hybridarm::ui

QTEST_MAIN(hybridarm::ui::MainWindowTest)
#include "main_window_test.moc"
