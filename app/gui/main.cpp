// hybridarm: the therapist's application.
#include <QApplication>
#include <QCommandLineParser>
#include <QMessageBox>
#include <QTimer>
#include <cstdio>

#include "app/common/profile_option.h"
#include "core/version.h"
#include "ui/main_window.h"

int main(int argc, char* argv[]) {
  QApplication app(argc, argv);
  QApplication::setApplicationName(QStringLiteral("hybridarm"));
  QApplication::setOrganizationName(QStringLiteral("HybridArm"));
  QApplication::setApplicationVersion(QString::fromUtf8(hybridarm::core::kSoftwareVersion.data(),
                                                        static_cast<qsizetype>(hybridarm::core::kSoftwareVersion.size())));

  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral("HybridArm: therapy sessions on the hybrid arm exoskeleton."));
  parser.addHelpOption();
  parser.addVersionOption();
  parser.addOption({QStringLiteral("profile"), QStringLiteral("Device profile (default: built-in paper-j2)."),
                    QStringLiteral("FILE")});
  parser.addOption({QStringLiteral("plant"), QStringLiteral("Exoskeleton to drive: sim (default)."),
                    QStringLiteral("KIND"), QStringLiteral("sim")});
  parser.addOption({QStringLiteral("quit-after"),
                    QStringLiteral("Close the window after MS milliseconds (smoke tests)."), QStringLiteral("MS")});
  parser.process(app);

  if (parser.value(QStringLiteral("plant")) != QLatin1String("sim")) {
    std::fprintf(stderr, "hybridarm: --plant: '%s' is not available; the choices are: sim\n",
                 qPrintable(parser.value(QStringLiteral("plant"))));
    return hybridarm::app::kExitUsage;
  }
  hybridarm::app::LoadedProfile loaded;
  try {
    loaded = hybridarm::app::loadProfileOption(parser.value(QStringLiteral("profile")));
  } catch (const hybridarm::core::ProfileError& e) {
    std::fprintf(stderr, "hybridarm: invalid device profile: %s\n", e.what());
    return hybridarm::app::kExitUsage;
  }

  hybridarm::ui::MainWindow window(loaded.profile, loaded.source);
  window.resize(1280, 800);
  window.show();
  if (parser.isSet(QStringLiteral("quit-after"))) {
    bool ok = false;
    const int ms = parser.value(QStringLiteral("quit-after")).toInt(&ok);
    if (!ok || ms < 0) {
      std::fprintf(stderr, "hybridarm: --quit-after: '%s' is not a number of milliseconds\n",
                   qPrintable(parser.value(QStringLiteral("quit-after"))));
      return hybridarm::app::kExitUsage;
    }
    QTimer::singleShot(ms, &app, &QApplication::quit);
  }
  return QApplication::exec();
}
