// The clinician's quick start (docs/clinician-quick-start.md), step by step through the real
// application wiring on the offscreen platform: a new patient, the patient and therapist in the
// session bar, robot in charge with its default settings, Start, the live plots, the emergency
// stop and its reset, Stop, the session in the review, and its pseudonymised CSV export. The
// screenshots it takes are the quick start's (docs/images/manifest.txt, #19): each at a fixed
// size, checked, so that scripts/update-doc-images.py compares like with like on any machine.
#include <QDir>
#include <QFile>
#include <QFrame>
#include <QLineEdit>
#include <QPushButton>
#include <QRadioButton>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTabWidget>
#include <QTemporaryDir>
#include <QtTest>

#include <qcustomplot.h>

#include "app/gui/gui_app.h"
#include "tests/ui/session_driver.h"
#include "ui/live_plot_panel.h"
#include "ui/mode_panel.h"
#include "ui/patient_dialog.h"
#include "ui/review_panel.h"
#include "ui/review_plot.h"
#include "ui/session_bar.h"
#include "ui/session_list_model.h"
#include "ui/session_status_bar.h"
#include "ui/therapy_controls.h"
#include "ui/therapy_page.h"

namespace hybridarm::ui {

namespace {
// Larger than the window and the dialog need with any font, so that they get exactly this size.
constexpr QSize kWindowSize{1600, 960};
constexpr QSize kDialogSize{440, 200};
}  // namespace

class QuickStartTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase();
  void theQuickStartsSteps();
  void cleanupTestCase();

 private:
  void screenshot(QWidget& w, QSize size, const QString& name);

  QTemporaryDir dir_;
  std::unique_ptr<app::GuiApp> gui_;
  std::unique_ptr<testing::SessionDriver> driver_;
};

void QuickStartTest::initTestCase() {
  QStandardPaths::setTestModeEnabled(true);  // QSettings away from the user's own
  QCoreApplication::setOrganizationName(QStringLiteral("HybridArmTest"));
  QCoreApplication::setApplicationName(QStringLiteral("hybridarm-quick-start-test"));
  QVERIFY(dir_.isValid());
  QVERIFY(QDir().mkpath(QStringLiteral(HYBRIDARM_TEST_ARTIFACTS)));
  ProfileChoice profile{core::defaultProfile(), QStringLiteral("built-in paper-j2"),
                        std::string(core::defaultProfileText())};
  gui_ = std::make_unique<app::GuiApp>(
      std::move(profile), dir_.filePath(QStringLiteral("hybridarm.sqlite")).toStdString());
  QVERIFY2(gui_->database().available(), qPrintable(gui_->database().error()));
  driver_ = std::make_unique<testing::SessionDriver>(*gui_);
  gui_->window().resize(kWindowSize);
  gui_->window().show();
  QVERIFY(QTest::qWaitForWindowExposed(&gui_->window()));
}

void QuickStartTest::cleanupTestCase() {
  const int faults = driver_ ? driver_->spontaneousFaults() : 0;
  driver_.reset();
  gui_.reset();
  if (faults > 0) qWarning("%d spontaneous supervisor fault(s) were reset during the test", faults);
}

void QuickStartTest::screenshot(QWidget& w, QSize size, const QString& name) {
  QCOMPARE(w.size(), size);  // else the layout needs more room than the test gives it
  const QPixmap shot = w.grab();
  QCOMPARE(shot.size(), size);
  const QString path = QDir(QStringLiteral(HYBRIDARM_TEST_ARTIFACTS)).filePath(name);
  QVERIFY2(shot.save(path), qPrintable(path));
}

void QuickStartTest::theQuickStartsSteps() {
  MainWindow& w = gui_->window();
  SessionController& c = gui_->controller();
  SessionBar* bar = w.sessionBar();
  TherapyControls* controls = w.therapyControls();

  // 1. A new patient: a pseudonymous code, and a name if the clinic wants one.
  {
    PatientDialog dialog(gui_->database(), &w);
    dialog.codeEdit()->setText(QStringLiteral("P-0107"));
    dialog.nameEdit()->setText(QStringLiteral("Jane Example"));
    dialog.resize(kDialogSize);
    dialog.show();
    QVERIFY(QTest::qWaitForWindowExposed(&dialog));
    screenshot(dialog, kDialogSize, QStringLiteral("quick-start-patient.png"));
    dialog.accept();
    QVERIFY(dialog.createdId().has_value());
  }

  // 2. The session bar: the patient, the therapist, the device; the simulated patient relaxed.
  bar->reloadPatients();
  bar->selectPatient(QStringLiteral("P-0107"));
  QCOMPARE(bar->patientCode(), QStringLiteral("P-0107"));
  bar->setTherapist(QStringLiteral("A. Therapist"));
  bar->setSimulatedPatient(core::SimulatedPatientKind::kRelaxedArm);

  // 3. Robot in charge, with its default settings.
  QRadioButton* robot = w.therapyPage()->modePanel()->button(core::ControlMode::kRobotInCharge);
  QTest::mouseClick(robot, Qt::LeftButton, {}, QPoint(10, robot->height() / 2));
  QVERIFY(robot->isChecked());

  // 4. Start, and the arm moves on the plots.
  QTest::mouseClick(controls->startButton(), Qt::LeftButton);
  QVERIFY2(c.sessionOpen(), qPrintable(controls->noticeText()));
  QVERIFY(driver_->driveToRunning());
  QCOMPARE(c.appliedConfig().mode, core::ControlMode::kRobotInCharge);
  QVERIFY(driver_->runFor(8.0));
  QTRY_VERIFY_WITH_TIMEOUT(
      w.sessionStatusBar()->recordingText().contains(QStringLiteral("written")), 5000);
  LivePlotPanel* live = w.therapyPage()->livePlot();
  live->renderFrame();
  screenshot(w, kWindowSize, QStringLiteral("quick-start-session.png"));

  // 5. The emergency stop: the banner says what happened and what to do; Reset is explicit.
  for (int attempt = 0; attempt < 3 && c.fault() != core::FaultCode::kEmergencyStop; ++attempt) {
    QVERIFY(driver_->driveToRunning());
    QTest::mousePress(controls->emergencyButton(), Qt::LeftButton);
    QTest::mouseRelease(controls->emergencyButton(), Qt::LeftButton);
    QVERIFY(driver_->waitForPhase(SessionPhase::kFault));
    if (c.fault() != core::FaultCode::kEmergencyStop) QVERIFY(driver_->resetToPaused());
  }
  QCOMPARE(c.fault(), core::FaultCode::kEmergencyStop);
  QVERIFY(!controls->faultBanner()->isHidden());
  QCOMPARE(controls->faultText(),
           QString::fromUtf8(core::clinicianMessage(core::FaultCode::kEmergencyStop).data()));
  live->renderFrame();
  screenshot(w, kWindowSize, QStringLiteral("quick-start-emergency-stop.png"));
  QVERIFY(driver_->resetToPaused());
  QCOMPARE(controls->startButton()->text(), QStringLiteral("Resume"));

  // 6. Stop ends the session and closes its record.
  const std::int64_t id = c.sessionId();
  QTest::mouseClick(controls->stopButton(), Qt::LeftButton);
  QVERIFY(driver_->waitForPhase(SessionPhase::kIdle));
  QVERIFY(!c.sessionOpen());

  // 7. The review: the session, its summary and plots.
  ReviewPanel* review = w.reviewPanel();
  w.tabs()->setCurrentWidget(review);
  QTRY_VERIFY_WITH_TIMEOUT(review->model()->rowOf(id) >= 0, 5000);
  QSignalSpy summary(review, &ReviewPanel::summaryReady);
  QVERIFY(review->openSession(id));
  QVERIFY(summary.count() > 0 || summary.wait(20000));
  QVERIFY(review->summary().has_value());
  QVERIFY(review->summary()->duration_s > 8.0);
  QVERIFY(review->summary()->q_max_deg - review->summary()->q_min_deg > 20.0);
  QVERIFY(review->summary()->emergency_stops >= 1);
  // #17: the plot loads one bucket per pixel column of its laid-out width by itself; the zoom in
  // and out that the quick start advised until then is not needed.
  ReviewPlot* plot = review->reviewPlot();
  QTRY_VERIFY_WITH_TIMEOUT(
      static_cast<int>(plot->loadedGrid().count) == plot->plot()->axisRect(0)->width(), 5000);
  screenshot(w, kWindowSize, QStringLiteral("quick-start-review.png"));

  // 8. Export CSV, pseudonymised: the patient's code, not the name.
  QSignalSpy exported(review, &ReviewPanel::exportFinished);
  const QString base = dir_.filePath(QStringLiteral("session-%1").arg(id));
  review->exportCsv(base, true);
  QVERIFY(exported.wait(30000));
  QVERIFY2(exported.front().front().toBool(), qPrintable(exported.front().at(1).toString()));
  QFile samples(base + QStringLiteral(".csv"));
  QVERIFY(samples.open(QIODevice::ReadOnly));
  const QByteArray head = samples.read(4096);
  QVERIFY(head.contains("P-0107"));
  QVERIFY(!head.contains("Jane Example"));
  QVERIFY(!head.contains("A. Therapist"));
  QVERIFY(QFile::exists(base + QStringLiteral("-events.csv")));
}

}  // namespace hybridarm::ui

QTEST_MAIN(hybridarm::ui::QuickStartTest)
#include "quick_start_test.moc"
