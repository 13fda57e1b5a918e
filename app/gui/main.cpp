// hybridarm: the therapist's application.
#include <QApplication>
#include <QCommandLineParser>
#include <QElapsedTimer>
#include <QFile>
#include <QIcon>
#include <QSettings>
#include <QTimer>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <optional>

#include "app/common/profile_option.h"
#include "app/gui/gui_app.h"
#include "app/gui/stop_signals.h"
#include "core/version.h"
#include "ui/plot_style.h"
#include "ui/session_bar.h"

namespace {

using hybridarm::app::kExitUsage;

/// The command line, checked before any GUI platform is needed.
struct GuiOptions {
  hybridarm::core::DeviceKind device = hybridarm::core::DeviceKind::kSimulated;
  int quit_after_ms = -1;
  QString theme;
  QString profile_path;
  QString db;
  QString screenshot;
  bool demo = false;
  bool ready_report = false;
};

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

int usage(const char* option, const QString& value, const char* what) {
  std::fprintf(stderr, "hybridarm: %s: '%s' %s\n", option, qPrintable(value), what);
  return kExitUsage;
}

void setApplicationNames() {
  QCoreApplication::setApplicationName(QStringLiteral("hybridarm"));
  QCoreApplication::setOrganizationName(QStringLiteral("HybridArm"));
  QCoreApplication::setApplicationVersion(
      QString::fromUtf8(hybridarm::core::kSoftwareVersion.data(),
                        static_cast<qsizetype>(hybridarm::core::kSoftwareVersion.size())));
}

void addOptions(QCommandLineParser& parser) {
  parser.setApplicationDescription(
      QStringLiteral("HybridArm: therapy sessions on the hybrid arm exoskeleton."));
  parser.addHelpOption();
  parser.addVersionOption();
  // "-platform" is one option, as Qt spells its own, not the letters p, l, a, ...
  parser.setSingleDashWordOptionMode(QCommandLineParser::ParseAsLongOptions);
  const auto add = [&parser](const char* name, const QString& help, const char* value = nullptr,
                             const char* fallback = nullptr) {
    QCommandLineOption option(QString::fromLatin1(name), help);
    if (value != nullptr) option.setValueName(QString::fromLatin1(value));
    if (fallback != nullptr) option.setDefaultValue(QString::fromLatin1(fallback));
    parser.addOption(option);
  };
  add("profile",
      QStringLiteral("Device profile (default: the last one chosen, else built-in paper-j2)."),
      "FILE");
  add("plant",
      QStringLiteral(
          "Exoskeleton the device box starts on: sim (default), can-emulated (the CANopen "
          "path to emulated nodes) or can (the profile's CAN interface)."),
      "KIND", "sim");
  add("db",
      QStringLiteral("Session database (default: %1).")
          .arg(QString::fromStdString(hybridarm::app::defaultDatabasePath().string())),
      "FILE");
  add("theme", QStringLiteral("system, light or dark (default: the last one chosen)."), "THEME");
  add("demo", QStringLiteral("Start a session at once for the demonstration patient DEMO-001."));
  add("quit-after", QStringLiteral("Close the window after MS milliseconds (smoke tests)."), "MS");
  add("screenshot", QStringLiteral("With --quit-after: save the window as a PNG before quitting."),
      "FILE");
  add("ready-report",
      QStringLiteral("Print 'ready <ms>' once the window is shown, and the GUI thread's CPU use at "
                     "exit."));
}

/// The options, or the exit code when the command line is wrong.
std::optional<int> checkOptions(const QCommandLineParser& parser, GuiOptions& out) {
  const QString plant = parser.value(QStringLiteral("plant"));
  const auto device = hybridarm::core::parseDeviceKind(plant.toStdString());
  if (!device)
    return usage("--plant", plant, "is not available; the choices are: sim, can-emulated, can");
  out.device = *device;
  if (parser.isSet(QStringLiteral("quit-after"))) {
    bool ok = false;
    out.quit_after_ms = parser.value(QStringLiteral("quit-after")).toInt(&ok);
    if (!ok || out.quit_after_ms < 0)
      return usage("--quit-after", parser.value(QStringLiteral("quit-after")),
                   "is not a number of milliseconds");
  }
  out.theme = parser.value(QStringLiteral("theme"));
  if (!out.theme.isEmpty() && out.theme != QLatin1String("system") &&
      out.theme != QLatin1String("light") && out.theme != QLatin1String("dark")) {
    return usage("--theme", out.theme, "is not one of: system, light, dark");
  }
  out.profile_path = parser.value(QStringLiteral("profile"));
  out.db = parser.value(QStringLiteral("db"));
  out.screenshot = parser.value(QStringLiteral("screenshot"));
  out.demo = parser.isSet(QStringLiteral("demo"));
  out.ready_report = parser.isSet(QStringLiteral("ready-report"));
  return std::nullopt;
}

std::optional<int> checkArguments(const QCommandLineParser& parser, GuiOptions& out) {
  if (!parser.positionalArguments().isEmpty()) {
    return usage("argument", parser.positionalArguments().front(), "is not an option");
  }
  return checkOptions(parser, out);
}

/// Options that QGuiApplication and QApplication take out of argv themselves (Qt's documentation
/// of their constructors).
bool isQtGuiOption(const QString& name) {
  static const QStringList qt_options{QStringLiteral("platform"),
                                      QStringLiteral("platformpluginpath"),
                                      QStringLiteral("platformtheme"),
                                      QStringLiteral("plugin"),
                                      QStringLiteral("qwindowgeometry"),
                                      QStringLiteral("qwindowicon"),
                                      QStringLiteral("qwindowtitle"),
                                      QStringLiteral("reverse"),
                                      QStringLiteral("session"),
                                      QStringLiteral("display"),
                                      QStringLiteral("geometry"),
                                      QStringLiteral("style"),
                                      QStringLiteral("stylesheet"),
                                      QStringLiteral("widgetcount"),
                                      QStringLiteral("nograb"),
                                      QStringLiteral("dograb"),
                                      QStringLiteral("sync"),
                                      QStringLiteral("qmljsdebugger")};
  return qt_options.contains(name);
}

/// Reads argv before any application object exists, so that --help, --version and a wrong
/// option need no display (#14). Qt's own GUI options are left for QApplication. The exit code
/// when the program ends here.
std::optional<int> preParse(int argc, char* argv[]) {
  QStringList args;
  for (int i = 0; i < argc; ++i) args << QString::fromLocal8Bit(argv[i]);
  QCommandLineParser parser;
  addOptions(parser);
  if (!parser.parse(args)) {
    const QStringList unknown = parser.unknownOptionNames();
    if (unknown.isEmpty() || !std::all_of(unknown.begin(), unknown.end(), isQtGuiOption)) {
      std::fprintf(stderr, "hybridarm: %s\nTry 'hybridarm --help'.\n",
                   qPrintable(parser.errorText()));
      return kExitUsage;
    }
    return std::nullopt;  // QApplication takes its options; the parse after it decides
  }
  if (parser.isSet(QStringLiteral("help")) || parser.isSet(QStringLiteral("help-all")) ||
      parser.isSet(QStringLiteral("version"))) {
    // A core application is all that help and version need: no platform plugin is loaded.
    QCoreApplication core(argc, argv);
    if (parser.isSet(QStringLiteral("version"))) parser.showVersion();
    parser.showHelp(0);
  }
  GuiOptions unused;
  return checkArguments(parser, unused);
}

/// The options from QApplication::arguments() (Qt's own taken out), or the exit code.
std::optional<int> parseCommandLine(const QStringList& args, GuiOptions& out) {
  QCommandLineParser parser;
  addOptions(parser);
  parser.process(args);  // help, version and errors print and exit here
  return checkArguments(parser, out);
}

/// The profile named by --profile, else the remembered one, else the built-in default.
std::optional<hybridarm::ui::ProfileChoice> loadProfile(QString path) {
  const QString remembered = QSettings().value(QStringLiteral("device/profile")).toString();
  if (path.isEmpty() && !remembered.isEmpty() && QFile::exists(remembered)) path = remembered;
  hybridarm::ui::ProfileChoice profile;
  try {
    hybridarm::app::LoadedProfile loaded = hybridarm::app::loadProfileOption(path);
    profile.profile = std::move(loaded.profile);
    profile.source = loaded.source;
    profile.json = std::move(loaded.json);
  } catch (const hybridarm::core::ProfileError& e) {
    std::fprintf(stderr, "hybridarm: invalid device profile: %s\n", e.what());
    return std::nullopt;
  }
  return profile;
}

/// --ready-report, --demo and --quit-after on the running application.
void scheduleSmokeTestHooks(const GuiOptions& o, hybridarm::app::GuiApp& gui,
                            const QElapsedTimer& since_main) {
  if (o.ready_report) {
    QTimer::singleShot(0, qApp, [&since_main] {
      std::printf("ready %.1f ms\n", static_cast<double>(since_main.nsecsElapsed()) * 1e-6);
      std::fflush(stdout);
    });
  }
  if (o.demo) {
    if (auto why =
            gui.startDemoSession(QStringLiteral("DEMO-001"), QStringLiteral("Demo therapist"))) {
      std::fprintf(stderr, "hybridarm: --demo: %s\n", qPrintable(*why));
    }
  }
  if (o.quit_after_ms >= 0) {
    hybridarm::ui::MainWindow* window = &gui.window();
    QTimer::singleShot(o.quit_after_ms, qApp, [window, shot = o.screenshot] {
      if (!shot.isEmpty() && !window->grab().save(shot))
        std::fprintf(stderr, "hybridarm: cannot write %s\n", qPrintable(shot));
      // exit(), not quit(): quit() would ask a running session whether to stop; the controller
      // ends the session and its record as the objects are destroyed.
      QCoreApplication::exit(0);
    });
  }
}

/// The main window with what the last run left (geometry, tab, choices), shown.
void showWindow(QApplication& app, hybridarm::app::GuiApp& gui, const GuiOptions& o) {
  hybridarm::ui::MainWindow& window = gui.window();
  window.sessionBar()->setDevice(o.device);
  window.resize(1440, 900);
  window.restoreSettings();
  window.show();
  QObject::connect(&app, &QApplication::aboutToQuit, &window, [&window] { window.saveSettings(); });
}

/// Ctrl-C and SIGTERM (a shutdown) end a running session as Stop does, then the program (#16).
void onStopSignal(hybridarm::app::GuiApp& gui, int signal_number) {
  std::fprintf(stderr, "hybridarm: %s: stopping the session, then quitting\n",
               signal_number == SIGTERM ? "SIGTERM" : "SIGINT");
  gui.stopAndQuit();
}

int runGui(QApplication& app, const GuiOptions& o, const QElapsedTimer& since_main) {
  QApplication::setApplicationDisplayName(QStringLiteral("HybridArm"));
  QApplication::setWindowIcon(QIcon(QStringLiteral(":/icons/hybridarm.png")));
  QApplication::setDesktopFileName(QStringLiteral(HYBRIDARM_APP_ID));
  const QString theme =
      o.theme.isEmpty() ? QSettings().value(QStringLiteral("view/theme")).toString() : o.theme;
  hybridarm::ui::applyTheme(app, hybridarm::ui::parseTheme(theme));
  auto profile = loadProfile(o.profile_path);
  if (!profile) return kExitUsage;

  hybridarm::app::GuiApp gui(std::move(*profile), o.db.isEmpty()
                                                      ? hybridarm::app::defaultDatabasePath()
                                                      : std::filesystem::path(o.db.toStdString()));
  const hybridarm::app::StopSignals stop_signals([&gui](int n) { onStopSignal(gui, n); });
  showWindow(app, gui, o);
  const double cpu_at_start = threadCpuSeconds();
  QElapsedTimer wall;
  wall.start();
  scheduleSmokeTestHooks(o, gui, since_main);
  const int rc = QApplication::exec();
  if (o.ready_report) {
    const double wall_s = static_cast<double>(wall.nsecsElapsed()) * 1e-9;
    std::printf("gui-thread-cpu %.1f %% of one core over %.1f s\n",
                100.0 * (threadCpuSeconds() - cpu_at_start) / wall_s, wall_s);
  }
  return rc;
}

}  // namespace

int main(int argc, char* argv[]) {
  QElapsedTimer since_main;
  since_main.start();
  setApplicationNames();
  if (const auto rc = preParse(argc, argv)) return *rc;
  QApplication app(argc, argv);
  GuiOptions options;
  if (const auto rc = parseCommandLine(QApplication::arguments(), options)) return *rc;
  return runGui(app, options, since_main);
}
