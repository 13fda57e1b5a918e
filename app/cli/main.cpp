// hybridarm-cli: headless research and batch work on the same core as the GUI.
#include <QApplication>
#include <QCoreApplication>
#include <QDir>
#include <QFile>
#include <QTemporaryDir>
#include <cstdio>
#include <cstring>
#include <exception>
#include <memory>
#include <optional>

#include "app/cli/cli_support.h"
#include "app/cli/commands.h"
#include "app/cli/sessions_command.h"
#include "app/common/profile_option.h"
#include "core/version.h"

namespace {

constexpr const char* kUsage =
    "Usage: hybridarm-cli COMMAND [options]\n"
    "\n"
    "Commands:\n"
    "  reproduce --out DIR [--json]      the paper's Figures 5a-10b as CSV and PNG, and its "
    "claims\n"
    "  sweep --param NAME --from A --to B --steps K [--mode patient|robot] [--out FILE]\n"
    "                                    vary one parameter, report peak torques against the "
    "limits\n"
    "  run --duration S [--mode passive|patient|robot|assist] [--realtime] [--seed N]\n"
    "               [--plant sim|can-emulated|can]\n"
    "               [--db FILE [--patient-code CODE] [--therapist NAME]]\n"
    "                                    a session on the simulated (or emulated CAN, or real)\n"
    "                                    exoskeleton, and its figures;\n"
    "                                    with --db it is recorded in the session database\n"
    "  balance --q0 DEG [--load patient|robot] [--cocontraction KPA]\n"
    "                                    bundle pressures that balance gravity at q0\n"
    "  sessions list|show|export|progress|report|plot ...\n"
    "                                    the recorded sessions: list, one in detail, CSV export,\n"
    "                                    a patient's progress, a session's report (PDF), plots\n"
    "  can load|decode ...               the CAN bus: its load for the profile, a capture decoded\n"
    "  identify --session ID [--db FILE] the arm's weight, inertia and friction from a session\n"
    "  calibrate --patient-code CODE [--db FILE] [--range DEG..DEG]\n"
    "                                    calibrate a patient's arm: a guarded motion, the fit,\n"
    "                                    stored for the patient's later sessions\n"
    "\n"
    "Every command takes --help and --profile FILE (default: the built-in paper-j2 profile).\n"
    "Options:\n"
    "  -h, --help     this text\n"
    "  -v, --version  the version\n";

/// Qt's GUI platform wants a runtime directory and warns on stderr when XDG_RUNTIME_DIR is unset,
/// as on a headless build machine (#14). A command that renders gets a private one (0700, removed
/// at exit) instead of the warning.
class RuntimeDirForRendering {
 public:
  RuntimeDirForRendering() {
    if (!qEnvironmentVariableIsEmpty("XDG_RUNTIME_DIR")) return;
    dir_.emplace(QDir::tempPath() + QStringLiteral("/hybridarm-cli-runtime-XXXXXX"));
    if (dir_->isValid()) qputenv("XDG_RUNTIME_DIR", QFile::encodeName(dir_->path()));
  }

 private:
  std::optional<QTemporaryDir> dir_;
};

/// Only the commands that draw figures need a GUI application (offscreen); the others run on a
/// core application and load no platform plugin.
bool rendersFigures(int argc, char* argv[]) {
  if (argc >= 2 && std::strcmp(argv[1], "reproduce") == 0) return true;
  return argc >= 3 && std::strcmp(argv[1], "sessions") == 0 &&
         (std::strcmp(argv[2], "report") == 0 || std::strcmp(argv[2], "plot") == 0);
}

int dispatch(QStringList args) {
  if (args.size() < 2) {
    std::fputs(kUsage, stderr);
    return hybridarm::app::kExitUsage;
  }
  const QString command = args.at(1);
  if (command == QLatin1String("-h") || command == QLatin1String("--help") ||
      command == QLatin1String("help")) {
    std::fputs(kUsage, stdout);
    return hybridarm::app::kExitOk;
  }
  if (command == QLatin1String("-v") || command == QLatin1String("--version")) {
    std::printf("hybridarm-cli %s\n", hybridarm::core::kSoftwareVersion.data());
    return hybridarm::app::kExitOk;
  }
  args.removeAt(1);
  args[0] = QStringLiteral("hybridarm-cli ") + command;
  try {
    if (command == QLatin1String("reproduce")) return hybridarm::app::runReproduceCommand(args);
    if (command == QLatin1String("sweep")) return hybridarm::app::runSweepCommand(args);
    if (command == QLatin1String("balance")) return hybridarm::app::runBalanceCommand(args);
    if (command == QLatin1String("run")) return hybridarm::app::runRunCommand(args);
    if (command == QLatin1String("sessions")) return hybridarm::app::runSessionsCommand(args);
    if (command == QLatin1String("can")) return hybridarm::app::runCanCommand(args);
    if (command == QLatin1String("identify")) return hybridarm::app::runIdentifyCommand(args);
    if (command == QLatin1String("calibrate")) return hybridarm::app::runCalibrateCommand(args);
    std::fprintf(stderr, "hybridarm-cli: unknown command '%s'\n\n%s", qPrintable(command), kUsage);
    return hybridarm::app::kExitUsage;
  } catch (const hybridarm::app::UsageError& e) {
    std::fprintf(stderr, "hybridarm-cli %s: %s\n", qPrintable(command), e.what());
    return hybridarm::app::kExitUsage;
  } catch (const hybridarm::core::ProfileError& e) {
    std::fprintf(stderr, "hybridarm-cli %s: invalid device profile: %s\n", qPrintable(command),
                 e.what());
    return hybridarm::app::kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hybridarm-cli %s: %s\n", qPrintable(command), e.what());
    return hybridarm::app::kExitFailure;
  }
}

}  // namespace

int main(int argc, char* argv[]) {
  QCoreApplication::setApplicationName(QStringLiteral("hybridarm-cli"));
  QCoreApplication::setApplicationVersion(
      QString::fromUtf8(hybridarm::core::kSoftwareVersion.data(),
                        static_cast<qsizetype>(hybridarm::core::kSoftwareVersion.size())));
  if (rendersFigures(argc, argv)) {
    // Headless by design: plots are rendered offscreen, whatever display the environment names.
    qputenv("QT_QPA_PLATFORM", "offscreen");
    const RuntimeDirForRendering runtime_dir;
    QApplication app(argc, argv);
    return dispatch(QCoreApplication::arguments());
  }
  QCoreApplication app(argc, argv);
  return dispatch(QCoreApplication::arguments());
}
