// hybridarm: the therapist's application.
#include <QApplication>
#include <QCommandLineParser>
#include <QElapsedTimer>
#include <QFile>
#include <QIcon>
#include <QSettings>
#include <QTimer>

#include <cstdio>
#include <ctime>

#include "app/common/profile_option.h"
#include "app/gui/gui_app.h"
#include "ui/session_bar.h"
#include "core/version.h"
#include "ui/plot_style.h"

namespace {

using hybridarm::app::kExitUsage;

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

int usage(const char* option, const QString& value, const char* what) {
  std::fprintf(stderr, "hybridarm: %s: '%s' %s\n", option, qPrintable(value), what);
  return kExitUsage;
}

}  // namespace

int main(int argc, char* argv[]) {
  QElapsedTimer since_main;
  since_main.start();
  QApplication app(argc, argv);
  QApplication::setApplicationName(QStringLiteral("hybridarm"));
  QApplication::setOrganizationName(QStringLiteral("HybridArm"));
  QApplication::setApplicationDisplayName(QStringLiteral("HybridArm"));
  QApplication::setApplicationVersion(
      QString::fromUtf8(hybridarm::core::kSoftwareVersion.data(),
                        static_cast<qsizetype>(hybridarm::core::kSoftwareVersion.size())));
  QApplication::setWindowIcon(QIcon(QStringLiteral(":/icons/hybridarm.png")));
  QApplication::setDesktopFileName(QStringLiteral("hybridarm"));

  QCommandLineParser parser;
  parser.setApplicationDescription(
      QStringLiteral("HybridArm: therapy sessions on the hybrid arm exoskeleton."));
  parser.addHelpOption();
  parser.addVersionOption();
  parser.addOption(
      {QStringLiteral("profile"),
       QStringLiteral("Device profile (default: the last one chosen, else built-in paper-j2)."),
       QStringLiteral("FILE")});
  parser.addOption(
      {QStringLiteral("plant"),
       QStringLiteral("Exoskeleton the device box starts on: sim (default), can-emulated (the CANopen "
                      "path to emulated nodes) or can (the profile's CAN interface)."),
       QStringLiteral("KIND"), QStringLiteral("sim")});
  parser.addOption(
      {QStringLiteral("db"),
       QStringLiteral("Session database (default: %1).")
           .arg(QString::fromStdString(hybridarm::app::defaultDatabasePath().string())),
       QStringLiteral("FILE")});
  parser.addOption({QStringLiteral("theme"),
                    QStringLiteral("system, light or dark (default: the last one chosen)."),
                    QStringLiteral("THEME")});
  parser.addOption(
      {QStringLiteral("demo"),
       QStringLiteral("Start a session at once for the demonstration patient DEMO-001.")});
  parser.addOption({QStringLiteral("quit-after"),
                    QStringLiteral("Close the window after MS milliseconds (smoke tests)."),
                    QStringLiteral("MS")});
  parser.addOption({QStringLiteral("screenshot"),
                    QStringLiteral("With --quit-after: save the window as a PNG before quitting."),
                    QStringLiteral("FILE")});
  parser.addOption(
      {QStringLiteral("ready-report"),
       QStringLiteral(
           "Print 'ready <ms>' once the window is shown, and the GUI thread's CPU use at exit.")});
  parser.process(app);

  const QString plant = parser.value(QStringLiteral("plant"));
  hybridarm::ui::DeviceKind device = hybridarm::ui::DeviceKind::kSimulated;
  if (!hybridarm::ui::parseDeviceKind(plant.toStdString(), device))
    return usage("--plant", plant, "is not available; the choices are: sim, can-emulated, can");
  int quit_after_ms = -1;
  if (parser.isSet(QStringLiteral("quit-after"))) {
    bool ok = false;
    quit_after_ms = parser.value(QStringLiteral("quit-after")).toInt(&ok);
    if (!ok || quit_after_ms < 0)
      return usage("--quit-after", parser.value(QStringLiteral("quit-after")),
                   "is not a number of milliseconds");
  }
  QString theme_text = parser.value(QStringLiteral("theme"));
  if (!theme_text.isEmpty() && theme_text != QLatin1String("system") &&
      theme_text != QLatin1String("light") && theme_text != QLatin1String("dark")) {
    return usage("--theme", theme_text, "is not one of: system, light, dark");
  }
  if (theme_text.isEmpty()) theme_text = QSettings().value(QStringLiteral("view/theme")).toString();
  hybridarm::ui::applyTheme(app, hybridarm::ui::parseTheme(theme_text));

  QString profile_path = parser.value(QStringLiteral("profile"));
  const QString remembered = QSettings().value(QStringLiteral("device/profile")).toString();
  if (profile_path.isEmpty() && !remembered.isEmpty() && QFile::exists(remembered))
    profile_path = remembered;
  hybridarm::ui::ProfileChoice profile;
  try {
    hybridarm::app::LoadedProfile loaded = hybridarm::app::loadProfileOption(profile_path);
    profile.profile = std::move(loaded.profile);
    profile.source = loaded.source;
  } catch (const hybridarm::core::ProfileError& e) {
    std::fprintf(stderr, "hybridarm: invalid device profile: %s\n", e.what());
    return kExitUsage;
  }
  if (profile_path.isEmpty()) {
    profile.json = std::string(hybridarm::core::defaultProfileText());
  } else if (QFile file(profile_path); file.open(QIODevice::ReadOnly)) {
    profile.json = file.readAll().toStdString();
  }

  const QString db = parser.value(QStringLiteral("db"));
  hybridarm::app::GuiApp gui(std::move(profile), db.isEmpty()
                                                     ? hybridarm::app::defaultDatabasePath()
                                                     : std::filesystem::path(db.toStdString()));
  hybridarm::ui::MainWindow& window = gui.window();
  window.sessionBar()->setDevice(device);
  window.resize(1440, 900);
  window.restoreSettings();
  window.show();
  QObject::connect(&app, &QApplication::aboutToQuit, &window, [&window] { window.saveSettings(); });

  const bool report = parser.isSet(QStringLiteral("ready-report"));
  const double cpu_at_start = threadCpuSeconds();
  QElapsedTimer wall;
  wall.start();
  if (report) {
    QTimer::singleShot(0, &app, [&since_main] {
      std::printf("ready %.1f ms\n", static_cast<double>(since_main.nsecsElapsed()) * 1e-6);
      std::fflush(stdout);
    });
  }
  if (parser.isSet(QStringLiteral("demo"))) {
    if (auto why =
            gui.startDemoSession(QStringLiteral("DEMO-001"), QStringLiteral("Demo therapist"))) {
      std::fprintf(stderr, "hybridarm: --demo: %s\n", qPrintable(*why));
    }
  }
  if (quit_after_ms >= 0) {
    const QString shot = parser.value(QStringLiteral("screenshot"));
    QTimer::singleShot(quit_after_ms, &app, [&window, shot] {
      if (!shot.isEmpty() && !window.grab().save(shot))
        std::fprintf(stderr, "hybridarm: cannot write %s\n", qPrintable(shot));
      // exit(), not quit(): quit() would ask a running session whether to stop; the controller
      // ends the session and its record as the objects are destroyed.
      QCoreApplication::exit(0);
    });
  }
  const int rc = QApplication::exec();
  if (report) {
    const double wall_s = static_cast<double>(wall.nsecsElapsed()) * 1e-9;
    std::printf("gui-thread-cpu %.1f %% of one core over %.1f s\n",
                100.0 * (threadCpuSeconds() - cpu_at_start) / wall_s, wall_s);
  }
  return rc;
}
