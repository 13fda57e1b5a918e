#include "app/gui/gui_app.h"

#include <QApplication>
#include <QStandardPaths>

#include "ui/session_bar.h"

namespace hybridarm::app {

std::filesystem::path defaultDatabasePath() {
  const QString dir = QStandardPaths::writableLocation(QStandardPaths::AppDataLocation);
  return std::filesystem::path(dir.toStdString()) / "hybridarm.sqlite";
}

GuiApp::GuiApp(ui::ProfileChoice profile, const std::filesystem::path& database_path)
    : database_(database_path),
      controller_(plants_, database_, adapter_, std::move(profile)),
      emergency_keys_([this] { controller_.emergencyStop(); },
                      [this] { return controller_.sessionOpen(); }),
      window_(std::make_unique<ui::MainWindow>(controller_, adapter_, database_)) {
  qApp->installEventFilter(&emergency_keys_);
}

GuiApp::~GuiApp() {
  qApp->removeEventFilter(&emergency_keys_);
  window_.reset();
}

std::optional<QString> GuiApp::startDemoSession(const QString& code, const QString& therapist) {
  ui::SessionBar* bar = window_->sessionBar();
  bar->reloadPatients();
  bar->selectPatient(code);
  if (bar->patientCode() != code) {
    core::PatientInfo info;
    info.code = code.toStdString();
    QString why;
    if (!database_.createPatient(info, &why)) return why;
    bar->reloadPatients();
    bar->selectPatient(code);
  }
  bar->setTherapist(therapist);
  if (auto why = window_->startFromPanels()) return why;
  if (!controller_.sessionOpen()) return QStringLiteral("the session did not start");
  return std::nullopt;
}

void GuiApp::stopAndQuit() {
  if (!controller_.sessionOpen()) {
    QCoreApplication::exit(0);
    return;
  }
  if (quitting_) return;  // a second signal while the motor ramps down changes nothing
  quitting_ = true;
  // Queued: the exit comes after the controller has finished the session and told the views.
  QObject::connect(
      &controller_, &ui::SessionController::sessionEnded, qApp, [] { QCoreApplication::exit(0); },
      Qt::QueuedConnection);
  controller_.stop();
}

}  // namespace hybridarm::app
