#include "ui/main_window.h"

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QCloseEvent>
#include <QFile>
#include <QFileDialog>
#include <QMenuBar>
#include <QMessageBox>
#include <QPushButton>
#include <QSettings>
#include <QStringList>
#include <QTabWidget>
#include <QVBoxLayout>

#include "core/version.h"
#include "ui/calibration_dialog.h"
#include "ui/facade_adapter.h"
#include "ui/live_plot_panel.h"
#include "ui/mode_panel.h"
#include "ui/paper_figures_panel.h"
#include "ui/parameters_panel.h"
#include "ui/progress_panel.h"
#include "ui/review_panel.h"
#include "ui/session_bar.h"
#include "ui/session_controller.h"
#include "ui/session_database.h"
#include "ui/session_limits_dialog.h"
#include "ui/session_status_bar.h"
#include "ui/simulated_arm_dialog.h"
#include "ui/therapy_controls.h"
#include "ui/therapy_page.h"

namespace hybridarm::ui {

MainWindow::MainWindow(SessionController& controller, FacadeAdapter& adapter,
                       SessionDatabase& database, QWidget* parent)
    : QMainWindow(parent), controller_(controller), adapter_(adapter), database_(database) {
  setWindowTitle(tr("HybridArm"));
  const core::DeviceProfile& profile = controller_.profile().profile;
  auto* central = new QWidget(this);
  session_bar_ = new SessionBar(database_, central);
  controls_ = new TherapyControls(central);
  tabs_ = new QTabWidget(central);
  therapy_ = new TherapyPage(controller_.joint(), profile.gravity_m_s2, tabs_);
  review_ = new ReviewPanel(database_, tabs_);
  progress_ = new ProgressPanel(database_, tabs_);
  paper_figures_ = new PaperFiguresPanel(controller_.joint(), profile.gravity_m_s2, tabs_);
  tabs_->addTab(therapy_, tr("&Therapy"));
  tabs_->addTab(review_, tr("&Review"));
  tabs_->addTab(progress_, tr("Pro&gress"));
  tabs_->addTab(paper_figures_, tr("Paper &figures"));
  auto* layout = new QVBoxLayout(central);
  layout->addWidget(session_bar_);
  layout->addWidget(controls_);
  layout->addWidget(tabs_, 1);
  setCentralWidget(central);
  status_ = new SessionStatusBar(this);
  setStatusBar(status_);
  session_bar_->setProfile(QString::fromStdString(profile.name), controller_.profile().source,
                           profileHash(controller_.profile()));
  buildMenus();
  connectPanels();
  status_->showStatus(controller_.status());
  QStringList notices;
  if (!database_.recovered().empty()) {
    notices << tr("%n session(s) interrupted by an earlier crash were closed and kept.", nullptr,
                  static_cast<int>(database_.recovered().size()));
  }
  notices << database_.permissionWarnings();  // #18: patient data others may read
  if (!notices.isEmpty())
    controls_->showNotice(notices.join(QLatin1Char('\n')),
                          !database_.permissionWarnings().isEmpty());
  if (!database_.available())
    controls_->showNotice(tr("The session database is unavailable: %1").arg(database_.error()),
                          true);
}

void MainWindow::connectPanels() {
  ParametersPanel* params = therapy_->parametersPanel();
  ModePanel* modes = therapy_->modePanel();
  LivePlotPanel* live = therapy_->livePlot();
  params->setChecker([this](const core::ControllerConfig& c) { return controller_.check(c); });
  connect(modes, &ModePanel::modeSelected, params, &ParametersPanel::setMode);
  connect(params, &ParametersPanel::applyRequested, this,
          [this](const core::ControllerConfig& c) { controller_.apply(c); });
  connect(
      session_bar_, &SessionBar::simulatedPatientChanged, params,
      [params](core::SimulatedPatientKind p) { params->setArmLoad(core::carriesArmWeight(p)); });
  connect(modes, &ModePanel::modeSelected, session_bar_, [this](core::ControlMode m) {
    session_bar_->suggestSimulatedPatient(m == core::ControlMode::kRobotInCharge
                                              ? core::SimulatedPatientKind::kRelaxedArm
                                              : core::SimulatedPatientKind::kCooperative);
  });
  connect(session_bar_, &SessionBar::profileChooseRequested, this, &MainWindow::chooseProfile);
  connect(controls_, &TherapyControls::startClicked, this, [this] { startFromPanels(); });
  connect(controls_, &TherapyControls::resumeClicked, this, [this] { controller_.resume(); });
  connect(controls_, &TherapyControls::stopClicked, &controller_, &SessionController::stop);
  connect(controls_, &TherapyControls::emergencyStopPressed, &controller_,
          &SessionController::emergencyStop);
  connect(controls_, &TherapyControls::resetClicked, &controller_, &SessionController::resetFault);
  connect(&adapter_, &FacadeAdapter::telemetry, live, &LivePlotPanel::append);
  connect(&controller_, &SessionController::configApplied, this,
          [params, modes](const core::ControllerConfig& c) {
            params->setApplied(c);
            modes->setInForce(c.mode);
          });
  connect(&controller_, &SessionController::profileChanged, this,
          [this, params, live](const core::JointProfile& j) {
            const auto& p = controller_.profile();
            params->setJoint(j, p.profile.gravity_m_s2);
            live->setLimits(livePlotLimits(j));
            session_bar_->setProfile(QString::fromStdString(p.profile.name), p.source,
                                     profileHash(p));
          });
  connect(&controller_, &SessionController::phaseChanged, this, [this](SessionPhase phase) {
    controls_->setPhase(phase);
    session_bar_->setLocked(phase != SessionPhase::kIdle);
    if (phase == SessionPhase::kIdle && close_after_stop_) close();
  });
  connect(&controller_, &SessionController::faultShown, controls_, &TherapyControls::showFault);
  connect(&controller_, &SessionController::faultCleared, controls_, &TherapyControls::clearFault);
  connect(&controller_, &SessionController::notice, this, [this](const QString& text, bool error) {
    controls_->showNotice(text, error);
    status_->showMessage(text, 8000);
  });
  connect(&controller_, &SessionController::sessionStarted, live, [live] { live->clear(); });
  connect(&controller_, &SessionController::statusChanged, status_, &SessionStatusBar::showStatus);
}

void MainWindow::buildMenus() {
  buildSessionMenu(*menuBar()->addMenu(tr("&Session")));
  buildViewMenu(*menuBar()->addMenu(tr("&View")));
  buildHelpMenu(*menuBar()->addMenu(tr("&Help")));
}

void MainWindow::buildSessionMenu(QMenu& session_menu) {
  QMenu* session = &session_menu;
  QAction* start = session->addAction(tr("&Start"), this, [this] {
    if (controller_.phase() == SessionPhase::kPaused ||
        controller_.phase() == SessionPhase::kYielded) {
      controller_.resume();
    } else {
      startFromPanels();
    }
  });
  start->setShortcut(QKeySequence(Qt::Key_F5));
  QAction* stop = session->addAction(tr("S&top"), &controller_, &SessionController::stop);
  stop->setShortcut(QKeySequence(Qt::SHIFT | Qt::Key_F5));
  QAction* estop = session->addAction(tr("&Emergency stop\tSpace, Esc"), &controller_,
                                      &SessionController::emergencyStop);
  estop->setToolTip(tr("Space and Esc stop the exoskeleton from anywhere in the application"));
  session->addAction(tr("&Reset fault"), &controller_, &SessionController::resetFault);
  session->addSeparator();
  QAction* patient =
      session->addAction(tr("&New patient…"), session_bar_, &SessionBar::createPatient);
  patient->setShortcut(QKeySequence::New);
  session->addAction(tr("Simulated &arm…"), this, &MainWindow::chooseSimulatedArm)
      ->setToolTip(tr("The arm and the joint friction the simulation carries, unknown to the "
                      "controller"));
  session->addAction(tr("&Calibrate arm…"), this, &MainWindow::chooseCalibration)
      ->setToolTip(tr("Weigh the patient's relaxed arm and the joint's friction by a guarded "
                      "motion; their sessions use the result"));
  session->addAction(tr("Safety &limits…"), this, &MainWindow::chooseSessionLimits)
      ->setToolTip(tr("The next session's joint-velocity limit and interaction threshold, "
                      "at most the profile's"));
  session->addSeparator();
  QAction* quit = session->addAction(tr("&Quit"), this, &QWidget::close);
  quit->setShortcut(QKeySequence::Quit);
}

void MainWindow::buildViewMenu(QMenu& view_menu) {
  QMenu* view = &view_menu;
  QMenu* theme = view->addMenu(tr("&Theme"));
  auto* themes = new QActionGroup(this);
  const Theme current = parseTheme(QSettings().value(QStringLiteral("view/theme")).toString());
  for (const auto& [t, name] :
       {std::pair{Theme::kSystem, tr("&System")}, std::pair{Theme::kLight, tr("&Light")},
        std::pair{Theme::kDark, tr("&Dark")}}) {
    QAction* a = theme->addAction(name, this, [this, t = t] { setTheme(t); });
    a->setCheckable(true);
    a->setChecked(t == current);
    themes->addAction(a);
  }
  QAction* full = view->addAction(tr("&Full screen"), this,
                                  [this] { setWindowState(windowState() ^ Qt::WindowFullScreen); });
  full->setShortcut(QKeySequence::FullScreen);
}

void MainWindow::buildHelpMenu(QMenu& help_menu) {
  QMenu* help = &help_menu;
  help->addAction(tr("&About HybridArm"), this, [this] {
    QMessageBox::about(
        this, tr("About HybridArm"),
        tr("<b>HybridArm</b> %1<br>Therapy sessions on the hybrid pneumatic / electric arm "
           "exoskeleton."
           "<br><br>Space or Esc: emergency stop, anywhere in the application.<br>Database: %2")
            .arg(QString::fromUtf8(core::kSoftwareVersion.data(),
                                   static_cast<qsizetype>(core::kSoftwareVersion.size())),
                 database_.displayPath().toHtmlEscaped()));
  });
}

void MainWindow::setTheme(Theme theme) {
  QSettings().setValue(QStringLiteral("view/theme"), themeName(theme));
  if (theme == Theme::kSystem) {
    controls_->showNotice(tr("The system theme is used from the next start."), false);
    return;
  }
  applyTheme(*qApp, theme);
}

SessionSetup MainWindow::setupFromBar() const {
  SessionSetup setup;
  setup.patient_id = session_bar_->patientId();
  setup.patient_code = session_bar_->patientCode();
  setup.therapist = session_bar_->therapist();
  setup.simulated_patient = session_bar_->simulatedPatient();
  setup.device = session_bar_->device();
  // The real exoskeleton carries the patient's own arm: a simulated one is for simulations.
  if (setup.device != core::DeviceKind::kCan) setup.plant_truth = plant_truth_;
  return setup;
}

std::optional<QString> MainWindow::startCalibration(const core::CalibrationRange& range) {
  return controller_.startCalibration(setupFromBar(), range);
}

void MainWindow::chooseCalibration() {
  CalibrationDialog dialog(controller_.profile().profile, this);
  if (dialog.exec() == QDialog::Accepted) (void)startCalibration(dialog.range());
}

std::optional<QString> MainWindow::startFromPanels() {
  const SessionSetup setup = setupFromBar();
  core::ControllerConfig config = therapy_->parametersPanel()->config();
  return controller_.start(setup, config);
}

void MainWindow::setPlantTruth(const core::PlantTruth& truth) {
  plant_truth_ = truth;
  controls_->showNotice(
      SimulatedArmDialog::describe(controller_.profile().profile.drivenJoint(), plant_truth_),
      false);
}

void MainWindow::chooseSessionLimits() {
  SessionLimitsDialog dialog(controller_.profile().profile, controller_.sessionLimits(), this);
  if (dialog.exec() != QDialog::Accepted) return;
  if (controller_.setSessionLimits(dialog.overrides())) return;  // the refusal is shown already
  controls_->showNotice(
      SessionLimitsDialog::describe(controller_.profile().profile, controller_.sessionLimits()),
      false);
}

void MainWindow::chooseSimulatedArm() {
  SimulatedArmDialog dialog(controller_.profile().profile.drivenJoint(), plant_truth_, this);
  if (dialog.exec() == QDialog::Accepted) setPlantTruth(dialog.truth());
}

void MainWindow::chooseProfile() {
  const QString path = QFileDialog::getOpenFileName(this, tr("Device profile"), QString(),
                                                    tr("Device profiles (*.json)"));
  if (!path.isEmpty()) offerProfile(path);
}

ProfileOffer MainWindow::offerProfile(const QString& path) {
  ProfileChoice choice;
  try {
    choice.profile = core::loadProfileFile(path.toStdString());
  } catch (const std::exception& e) {
    controls_->showNotice(
        tr("The profile cannot be used: %1").arg(QString::fromStdString(e.what())), true);
    return ProfileOffer::kRefused;
  }
  QFile file(path);
  if (file.open(QIODevice::ReadOnly)) choice.json = file.readAll().toStdString();
  choice.source = path;
  const QString name = QString::fromStdString(choice.profile.name);
  // #16: every limit of the sessions that follow comes from the profile, so the therapist sees
  // which one (name and hash, as the record will keep them) before it is used or kept.
  QMessageBox box(QMessageBox::Question, tr("Device profile"),
                  tr("Use the device profile \"%1\"?").arg(name), QMessageBox::NoButton, this);
  box.setObjectName(QStringLiteral("profileConfirmation"));
  box.setInformativeText(tr("SHA-256 %1\nfrom %2\n\nIts ratings bound every setting and limit "
                            "of the sessions that follow. As the default, it is also used at "
                            "every start of HybridArm.")
                             .arg(profileHash(choice), path));
  QPushButton* as_default = box.addButton(tr("Use and make &default"), QMessageBox::AcceptRole);
  as_default->setObjectName(QStringLiteral("makeDefault"));
  QPushButton* once = box.addButton(tr("Use &until HybridArm closes"), QMessageBox::ApplyRole);
  once->setObjectName(QStringLiteral("useOnce"));
  box.addButton(QMessageBox::Cancel);
  box.setDefaultButton(once);
  box.exec();
  if (box.clickedButton() != as_default && box.clickedButton() != once)
    return ProfileOffer::kCancelled;
  if (controller_.setProfile(std::move(choice))) return ProfileOffer::kRefused;
  if (box.clickedButton() != as_default) return ProfileOffer::kInForce;
  QSettings().setValue(QStringLiteral("device/profile"), path);
  controls_->showNotice(tr("\"%1\" is the default device profile from now on.").arg(name), false);
  return ProfileOffer::kDefault;
}

void MainWindow::restoreSettings() {
  QSettings s;
  restoreGeometry(s.value(QStringLiteral("window/geometry")).toByteArray());
  restoreState(s.value(QStringLiteral("window/state")).toByteArray());
  tabs_->setCurrentIndex(s.value(QStringLiteral("window/tab"), 0).toInt());
  session_bar_->setTherapist(s.value(QStringLiteral("session/therapist")).toString());
  session_bar_->selectPatient(s.value(QStringLiteral("session/patient")).toString());
  // By name: the enum's order is no promise to a settings file.
  const auto patient = core::parseSimulatedPatientName(
      s.value(QStringLiteral("session/simulated_patient_name")).toString().toStdString());
  if (patient) session_bar_->setSimulatedPatient(*patient);
  therapy_->livePlot()->setWindowSeconds(s.value(QStringLiteral("plot/window_s"), 10.0).toDouble());
  therapy_->livePlot()->setAutoscale(s.value(QStringLiteral("plot/autoscale"), true).toBool());
}

void MainWindow::saveSettings() const {
  QSettings s;
  s.setValue(QStringLiteral("window/geometry"), saveGeometry());
  s.setValue(QStringLiteral("window/state"), saveState());
  s.setValue(QStringLiteral("window/tab"), tabs_->currentIndex());
  s.setValue(QStringLiteral("session/therapist"), session_bar_->therapist());
  s.setValue(QStringLiteral("session/patient"), session_bar_->patientCode());
  const std::string_view patient = core::simulatedPatientName(session_bar_->simulatedPatient());
  s.setValue(QStringLiteral("session/simulated_patient_name"),
             QString::fromUtf8(patient.data(), static_cast<qsizetype>(patient.size())));
  s.setValue(QStringLiteral("plot/window_s"), therapy_->livePlot()->windowSeconds());
  s.setValue(QStringLiteral("plot/autoscale"), therapy_->livePlot()->autoscale());
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (controller_.sessionOpen() && close_after_stop_) {
    event->ignore();  // already ramping down to close: asked once is enough
    return;
  }
  if (controller_.sessionOpen()) {
    const auto answer = QMessageBox::question(
        this, tr("Session running"),
        tr("A session is running. Stop it (the motor ramps down and the recording "
           "is saved) and quit?"));
    if (answer == QMessageBox::Yes) {
      close_after_stop_ = true;
      controller_.stop();
    }
    // Not driving (paused, a fault): the session ended at once, inside this event, where a
    // close() from phaseChanged would be ignored.
    if (answer != QMessageBox::Yes || controller_.sessionOpen()) {
      event->ignore();
      return;
    }
  }
  saveSettings();
  event->accept();
}

}  // namespace hybridarm::ui
