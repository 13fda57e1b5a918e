// A therapist's session on the simulated exoskeleton, end to end through the real application
// wiring (app/gui GuiApp) on the offscreen platform: create a patient, start, see the samples
// reach the plots, change the mode and Kd, refuse what must be refused, stop by key and by
// button, read the message, reset, stop; then find the session in the review and in the
// database with its parameter changes and events (issue #6). Screenshots of the window during
// the session and of the review go to test-artifacts/.
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QLabel>
#include <QPushButton>
#include <QRadioButton>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTabWidget>
#include <QTemporaryDir>
#include <QtTest>

#include <qcustomplot.h>

#include <atomic>
#include <thread>

#include "app/gui/gui_app.h"
#include "core/safety/supervisor_status.h"
#include "tests/ui/session_driver.h"
#include "tests/ui/stored_session.h"
#include "ui/field_row.h"
#include "ui/live_plot_panel.h"
#include "ui/mode_panel.h"
#include "ui/parameters_panel.h"
#include "ui/patient_dialog.h"
#include "ui/plot_style.h"
#include "ui/review_panel.h"
#include "ui/review_plot.h"
#include "ui/session_bar.h"
#include "ui/session_list_model.h"
#include "ui/session_status_bar.h"
#include "ui/therapy_controls.h"
#include "ui/therapy_page.h"

namespace hybridarm::ui {

using core::FaultCode;

class TherapistSessionTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase();
  void aSimulatedSessionEndToEnd();
  void theStopFlagActsWhileTheGuiThreadIsBusy();
  void theDeviceGivesWayToAPatientWhoFights();
  void readableInTheDarkTheme();
  void cleanupTestCase();

 private:
  bool driveToRunning() { return driver_->driveToRunning(); }
  bool waitForPhase(SessionPhase phase) { return driver_->waitForPhase(phase); }
  bool runFor(double seconds) { return driver_->runFor(seconds); }
  bool eStopAndCheck(const std::function<void()>& press);
  void resetToPaused();
  void screenshot(QWidget& w, const QString& name);
  QString artifact(const QString& name) const {
    return QDir(QStringLiteral(HYBRIDARM_TEST_ARTIFACTS)).filePath(name);
  }

  QTemporaryDir dir_;
  std::unique_ptr<app::GuiApp> gui_;
  /// Resets a fault the loaded test machine may cause (a cycle-timing fault is the supervisor
  /// doing its job; the test is about the UI).
  std::unique_ptr<testing::SessionDriver> driver_;
  int other_faults_ = 0;  ///< faults that latched before an e-stop the test pressed
};

void TherapistSessionTest::initTestCase() {
  QStandardPaths::setTestModeEnabled(true);  // QSettings away from the user's own
  QCoreApplication::setOrganizationName(QStringLiteral("HybridArmTest"));
  QCoreApplication::setApplicationName(QStringLiteral("hybridarm-test"));
  QVERIFY(dir_.isValid());
  QVERIFY(QDir().mkpath(QStringLiteral(HYBRIDARM_TEST_ARTIFACTS)));
  ProfileChoice profile{core::defaultProfile(), QStringLiteral("built-in paper-j2"),
                        std::string(core::defaultProfileText())};
  gui_ = std::make_unique<app::GuiApp>(
      std::move(profile), dir_.filePath(QStringLiteral("sessions.sqlite")).toStdString());
  QVERIFY2(gui_->database().available(), qPrintable(gui_->database().error()));
  driver_ = std::make_unique<testing::SessionDriver>(*gui_);
  gui_->window().resize(1440, 900);
  gui_->window().show();
  QVERIFY(QTest::qWaitForWindowExposed(&gui_->window()));
}

void TherapistSessionTest::cleanupTestCase() {
  const int faults = (driver_ ? driver_->spontaneousFaults() : 0) + other_faults_;
  driver_.reset();
  gui_.reset();
  if (faults > 0) qWarning("%d spontaneous supervisor fault(s) were reset during the test", faults);
}

bool TherapistSessionTest::eStopAndCheck(const std::function<void()>& press) {
  SessionController& c = gui_->controller();
  for (int attempt = 0; attempt < 3; ++attempt) {
    if (!driveToRunning()) return false;
    press();
    if (!waitForPhase(SessionPhase::kFault)) return false;
    if (c.fault() == FaultCode::kEmergencyStop) return true;
    // Another fault latched first (a loaded machine): reset and press again.
    ++other_faults_;
    resetToPaused();
  }
  return false;
}

void TherapistSessionTest::resetToPaused() { QVERIFY(driver_->resetToPaused()); }

void TherapistSessionTest::screenshot(QWidget& w, const QString& name) {
  const QPixmap shot = w.grab();
  QVERIFY(!shot.isNull());
  QVERIFY2(shot.save(artifact(name)), qPrintable(artifact(name)));
}

void TherapistSessionTest::aSimulatedSessionEndToEnd() {
  MainWindow& w = gui_->window();
  SessionController& c = gui_->controller();
  SessionBar* bar = w.sessionBar();
  TherapyControls* controls = w.therapyControls();
  ParametersPanel* params = w.therapyPage()->parametersPanel();
  LivePlotPanel* live = w.therapyPage()->livePlot();

  // A patient is created through the dialog (as the therapist would, without its modal loop).
  {
    PatientDialog dialog(gui_->database(), &w);
    dialog.codeEdit()->setText(QStringLiteral("P-0042"));
    dialog.nameEdit()->setText(QStringLiteral("Jane Example"));
    dialog.accept();
    QVERIFY(dialog.createdId().has_value());
    PatientDialog duplicate(gui_->database(), &w);
    duplicate.codeEdit()->setText(QStringLiteral("P-0042"));
    duplicate.accept();
    QVERIFY(!duplicate.createdId().has_value());  // the store's refusal is shown in the dialog
  }
  bar->reloadPatients();
  bar->selectPatient(QStringLiteral("P-0042"));
  QCOMPARE(bar->patientCode(), QStringLiteral("P-0042"));

  // Start without a therapist's name is refused, with the reason shown.
  bar->setTherapist(QString());
  QTest::mouseClick(controls->startButton(), Qt::LeftButton);
  QCOMPARE(c.phase(), SessionPhase::kIdle);
  QVERIFY2(controls->noticeText().contains(QStringLiteral("therapist")),
           qPrintable(controls->noticeText()));

  bar->setTherapist(QStringLiteral("Dr. Test"));
  QTest::mouseClick(controls->startButton(), Qt::LeftButton);
  QVERIFY2(c.sessionOpen(), qPrintable(controls->noticeText()));
  QVERIFY(!bar->patientBox()->isEnabled());  // the session bar is locked during a session
  QVERIFY(driveToRunning());

  // Samples reach the plots.
  QTRY_VERIFY_WITH_TIMEOUT(live->buffer().size() > 300, 10000);
  QTRY_VERIFY_WITH_TIMEOUT(live->pointCount(Trace::kAngle) > 0 && live->pointCount(Trace::kQh) > 0,
                           5000);
  QTRY_VERIFY_WITH_TIMEOUT(
      w.sessionStatusBar()->recordingText().contains(QStringLiteral("written")), 5000);

  // A second Start while running is refused.
  QVERIFY(!controls->startButton()->isEnabled());
  SessionSetup setup{bar->patientId(), bar->patientCode(), bar->therapist(),
                     core::SimulatedPatientKind::kCooperative};
  const auto refused = c.start(setup, params->config());
  QVERIFY(refused.has_value());
  QVERIFY2(refused->contains(QStringLiteral("already running")), qPrintable(*refused));
  QVERIFY(controls->noticeText().contains(QStringLiteral("already running")));

  // An invalid input cannot be applied and its field says why.
  params->stiffnessField()->spin()->setValue(20.0);  // patient in charge allows at most 5
  QVERIFY(params->stiffnessField()->hasError());
  QVERIFY(params->stiffnessField()->error().contains(QStringLiteral("stiffness Kd = 20")));
  QVERIFY(!params->applyButton()->isEnabled());
  QCOMPARE(c.appliedConfig().stiffness_nm_per_rad, 0.0);
  const auto invalid = c.apply(params->config());
  QVERIFY(invalid.has_value());

  // Change the mode and Kd while running: robot in charge with Kd 250, applied bumplessly.
  QRadioButton* robot = w.therapyPage()->modePanel()->button(core::ControlMode::kRobotInCharge);
  QTest::mouseClick(robot, Qt::LeftButton, {},
                    QPoint(10, robot->height() / 2));  // on its indicator
  QCOMPARE(params->mode(), core::ControlMode::kRobotInCharge);
  QVERIFY(!params->stiffnessField()->hasError());
  params->stiffnessField()->spin()->setValue(250.0);
  QVERIFY(params->applyButton()->isEnabled());
  QTest::mouseClick(params->applyButton(), Qt::LeftButton);
  QCOMPARE(c.appliedConfig().mode, core::ControlMode::kRobotInCharge);
  QCOMPARE(c.appliedConfig().stiffness_nm_per_rad, 250.0);
  QVERIFY(!params->pending());
  QVERIFY(w.therapyPage()
              ->modePanel()
              ->button(core::ControlMode::kRobotInCharge)
              ->text()
              .contains(QStringLiteral("in force")));

  // The window during the session, with several seconds of the robot moving the arm.
  QVERIFY(driveToRunning());
  QVERIFY(runFor(8.0));
  live->renderFrame();
  screenshot(w, QStringLiteral("main-window-session.png"));

  // Emergency stop by key: Space, with the focus in a field (the key must not edit it).
  params->stiffnessField()->spin()->setFocus();
  QVERIFY(eStopAndCheck([&] { QTest::keyClick(params->stiffnessField()->spin(), Qt::Key_Space); }));
  QCOMPARE(gui_->adapter().supervisorState(), core::SupervisorState::kFault);
  QCOMPARE(params->stiffnessField()->value(), 250.0);
  QVERIFY(!controls->faultBanner()->isHidden());
  QCOMPARE(controls->faultText(),
           QString::fromUtf8(core::clinicianMessage(FaultCode::kEmergencyStop).data()));
  QTRY_VERIFY_WITH_TIMEOUT(w.sessionStatusBar()->supervisorText().contains(QStringLiteral("fault")),
                           5000);
  live->renderFrame();
  screenshot(w, QStringLiteral("main-window-emergency-stop.png"));

  // Reset is explicit; then Resume.
  resetToPaused();
  QVERIFY(controls->faultBanner()->isHidden());
  QCOMPARE(controls->startButton()->text(), QStringLiteral("Resume"));

  // Emergency stop by the button (it acts on press), then by Esc.
  QVERIFY(eStopAndCheck([&] { QTest::mousePress(controls->emergencyButton(), Qt::LeftButton); }));
  QTest::mouseRelease(controls->emergencyButton(), Qt::LeftButton);
  QVERIFY(!controls->faultBanner()->isHidden());
  resetToPaused();
  QVERIFY(eStopAndCheck([&] { QTest::keyClick(&w, Qt::Key_Escape); }));
  resetToPaused();

  // Stop ends the session and closes its record.
  const std::int64_t id = c.sessionId();
  QVERIFY(id > 0);
  QTest::mouseClick(controls->stopButton(), Qt::LeftButton);
  QVERIFY(waitForPhase(SessionPhase::kIdle));
  QVERIFY(!c.sessionOpen());
  QVERIFY(bar->patientBox()->isEnabled());

  // The session is in the review list ...
  ReviewPanel* review = w.reviewPanel();
  QTRY_VERIFY_WITH_TIMEOUT(review->model()->rowOf(id) >= 0, 5000);
  const core::SessionSummary& listed =
      review->model()->sessions()[static_cast<std::size_t>(review->model()->rowOf(id))];
  QCOMPARE(QString::fromStdString(listed.patient_code), QStringLiteral("P-0042"));
  QCOMPARE(QString::fromStdString(listed.therapist), QStringLiteral("Dr. Test"));
  QVERIFY(listed.end_reason == core::EndReason::kStopped);
  QVERIFY(listed.samples_written > 5000);
  QCOMPARE(listed.samples_dropped, 0);

  // ... and in the database with its parameter changes (who made them) and its events.
  const auto stored = testing::readStoredSession(gui_->database().path(), id);
  const auto& changes = stored.changes;
  const auto has_change = [&](const char* name, const char* value) {
    return std::any_of(changes.begin(), changes.end(), [&](const core::ParameterChange& p) {
      return p.name == name && p.new_value_json == value && p.actor == core::Actor::kTherapist &&
             p.actor_name == "Dr. Test";
    });
  };
  QVERIFY(has_change("controller.stiffness_nm_per_rad", "250.0"));
  QVERIFY(has_change("controller.mode", "\"robot_in_charge\""));
  const auto& events = stored.events;
  const auto count = [&](core::EventKind kind, std::optional<std::int64_t> code = std::nullopt) {
    return std::count_if(events.begin(), events.end(), [&](const core::SessionEvent& e) {
      return e.kind == kind && (!code || e.code == code);
    });
  };
  QVERIFY(count(core::EventKind::kEmergencyStop) >= 3);
  QVERIFY(count(core::EventKind::kFault, static_cast<std::int64_t>(FaultCode::kEmergencyStop)) >=
          3);
  QCOMPARE(count(core::EventKind::kModeSwitch), 1);
  QVERIFY(stored.black_boxes > 0);  // the first e-stop's black box was kept with its fault

  // The review: summary, plots with markers, exports.
  w.tabs()->setCurrentWidget(review);
  QSignalSpy summary(review, &ReviewPanel::summaryReady);
  QVERIFY(review->openSession(id));
  QVERIFY(summary.count() > 0 || summary.wait(20000));
  QVERIFY(review->summary().has_value());
  QVERIFY(review->summary()->duration_s > 8.0);
  QVERIFY(review->summary()->q_max_deg - review->summary()->q_min_deg >
          20.0);  // the robot moved the arm
  QVERIFY(review->summary()->emergency_stops >= 3);
  QVERIFY(review->reviewPlot()->plot()->graphCount() >= 4);
  QVERIFY(review->reviewPlot()->plot()->graph(0)->dataCount() > 10);
  QVERIFY(review->reviewPlot()->markerCount() >= 4);
  const int loads = review->reviewPlot()->loads();
  review->reviewPlot()->setTimeRange(2.0, 6.0);  // zoom: a new decimated load for the view
  QVERIFY(review->reviewPlot()->loads() > loads);
  review->reviewPlot()->setTimeRange(0.0, review->summary()->duration_s);
  screenshot(w, QStringLiteral("review-window.png"));
  QString error;
  QVERIFY2(review->reviewPlot()->savePlot(artifact(QStringLiteral("review-plot.png")), &error),
           qPrintable(error));
  QVERIFY2(review->reviewPlot()->savePlot(artifact(QStringLiteral("review-plot.pdf")), &error),
           qPrintable(error));
  QSignalSpy exported(review, &ReviewPanel::exportFinished);
  const QString base = dir_.filePath(QStringLiteral("export"));
  review->exportCsv(base, true);
  QVERIFY(exported.wait(30000));
  QVERIFY2(exported.front().front().toBool(), qPrintable(exported.front().at(1).toString()));
  QFile events_csv(base + QStringLiteral("-events.csv"));
  QVERIFY(events_csv.open(QIODevice::ReadOnly));
  const QByteArray events_text = events_csv.readAll();
  QVERIFY(events_text.contains("stiffness_nm_per_rad"));
  QVERIFY(!events_text.contains("Dr. Test"));  // pseudonymised: names left out
  QVERIFY(QFile::exists(base + QStringLiteral(".csv")));
}

void TherapistSessionTest::theStopFlagActsWhileTheGuiThreadIsBusy() {
  // The e-stop is one atomic store into the loop's flag: the loop reads it on its next cycle even
  // while the GUI thread is blocked (here: a busy loop of 400 ms that processes no events; the
  // stop comes from another thread, as a hardware button's thread would).
  MainWindow& w = gui_->window();
  SessionController& c = gui_->controller();
  w.tabs()->setCurrentIndex(0);
  w.sessionBar()->setSimulatedPatient(core::SimulatedPatientKind::kRelaxedArm);
  QTest::mouseClick(w.therapyControls()->startButton(), Qt::LeftButton);
  QVERIFY2(c.sessionOpen(), qPrintable(w.therapyControls()->noticeText()));
  std::int64_t first_stop_ns = -1;
  const auto watch = connect(&gui_->adapter(), &FacadeAdapter::telemetry, this,
                             [&](std::span<const core::TelemetrySample> batch) {
                               for (const auto& s : batch) {
                                 if (s.emergency_stop && first_stop_ns < 0)
                                   first_stop_ns = s.loop_time_ns;
                               }
                             });
  for (int attempt = 0; attempt < 3 && first_stop_ns < 0; ++attempt) {
    QVERIFY(driveToRunning());
    gui_->adapter().drainNow();
    const std::int64_t busy_from_ns = gui_->adapter().lastLoopTimeNs();
    // Another thread presses once the GUI thread is blocked: it waits for that, not for a time.
    std::atomic<bool> blocked{false};
    std::thread presser([this, &blocked] {
      while (!blocked.load()) std::this_thread::yield();
      gui_->adapter().emergencyStop();
    });
    QElapsedTimer busy;
    busy.start();
    blocked = true;
    while (busy.elapsed() < 400) {
    }
    presser.join();
    gui_->adapter().drainNow();
    if (first_stop_ns < 0) continue;
    // The loop saw the flag while the GUI thread was blocked for 400 ms.
    QVERIFY2(first_stop_ns - busy_from_ns < 300'000'000,
             qPrintable(QString::number(first_stop_ns - busy_from_ns)));
  }
  disconnect(watch);
  QVERIFY(first_stop_ns >= 0);
  QVERIFY(waitForPhase(SessionPhase::kFault));
  if (c.fault() != FaultCode::kEmergencyStop)
    qWarning("another fault latched before the e-stop: %s", core::technicalName(c.fault()).data());
  QTest::mouseClick(w.therapyControls()->stopButton(), Qt::LeftButton);
  QVERIFY(waitForPhase(SessionPhase::kIdle));
  const auto sessions = testing::readStoredSession(gui_->database().path(), 0).sessions;
  QCOMPARE(sessions.size(), std::size_t{2});
  QVERIFY(sessions.back().end_reason == core::EndReason::kFault);  // stopped while in the fault
}

void TherapistSessionTest::theDeviceGivesWayToAPatientWhoFights() {
  // Robot in charge with a patient who holds the arm where the session starts: the interaction
  // reflex yields (#16); the window says so, offers Resume, and Resume reaches the loop.
  MainWindow& w = gui_->window();
  SessionController& c = gui_->controller();
  w.tabs()->setCurrentIndex(0);
  w.sessionBar()->setSimulatedPatient(core::SimulatedPatientKind::kResisting);
  QRadioButton* robot = w.therapyPage()->modePanel()->button(core::ControlMode::kRobotInCharge);
  QTest::mouseClick(robot, Qt::LeftButton, {}, QPoint(10, robot->height() / 2));
  QTest::mouseClick(w.therapyControls()->startButton(), Qt::LeftButton);
  QVERIFY2(c.sessionOpen(), qPrintable(w.therapyControls()->noticeText()));
  QVERIFY2(driver_->waitForPhase(SessionPhase::kYielded, 20000),
           qPrintable(w.therapyControls()->noticeText()));
  QCOMPARE(w.therapyControls()->startButton()->text(), QStringLiteral("Resume"));
  QVERIFY(w.therapyControls()->startButton()->isEnabled());
  QVERIFY(w.therapyControls()->noticeText().contains(QStringLiteral("stopped pushing")));
  screenshot(w, QStringLiteral("main-window-yielded.png"));
  // Resume: at least one cycle runs without the yield (the patient may at once cause another).
  bool resumed = false;
  const std::uint32_t yield_bit = core::limitBit(core::SafetyLimit::kInteractionYield);
  const auto watch =
      connect(&gui_->adapter(), &FacadeAdapter::telemetry, this,
              [&](std::span<const core::TelemetrySample> batch) {
                for (const auto& s : batch) {
                  resumed |= s.outputs.supervisor_state == core::SupervisorState::kRunning &&
                             (s.outputs.active_limits & yield_bit) == 0;
                }
              });
  QTest::mouseClick(w.therapyControls()->startButton(), Qt::LeftButton);
  QTRY_VERIFY_WITH_TIMEOUT(resumed, 5000);
  disconnect(watch);
  QTest::mouseClick(w.therapyControls()->stopButton(), Qt::LeftButton);
  QVERIFY(driver_->waitForPhase(SessionPhase::kIdle, 20000));
  w.sessionBar()->setSimulatedPatient(core::SimulatedPatientKind::kRelaxedArm);
}

void TherapistSessionTest::readableInTheDarkTheme() {
  // The same window in the dark palette: the plots restyle from the palette (artifacts to look at).
  MainWindow& w = gui_->window();
  applyTheme(*qApp, Theme::kDark);
  QTRY_VERIFY_WITH_TIMEOUT(isDark(w.palette()), 5000);
  w.tabs()->setCurrentIndex(0);
  w.therapyPage()->livePlot()->renderFrame();
  screenshot(w, QStringLiteral("main-window-dark.png"));
  w.tabs()->setCurrentWidget(w.reviewPanel());
  QSignalSpy summary(w.reviewPanel(), &ReviewPanel::summaryReady);
  const std::int64_t longest =
      w.reviewPanel()->model()->sessions().back().id;  // newest first: the first session
  if (w.reviewPanel()->openSessionId() != longest) {
    QVERIFY(w.reviewPanel()->openSession(longest));
    QVERIFY(summary.wait(20000));
  }
  screenshot(w, QStringLiteral("review-window-dark.png"));
  applyTheme(*qApp, Theme::kLight);
}

}  // namespace hybridarm::ui

QTEST_MAIN(hybridarm::ui::TherapistSessionTest)
#include "therapist_session_test.moc"
