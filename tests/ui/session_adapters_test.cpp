// #15: "is what the GUI runs the same as what was tested headless?" The same session asked for
// through the GUI's adapter (SessionController, as the Start button does) and through the CLI's
// (`hybridarm-cli run`, the executable) must leave the same record: the controller's settings,
// the device with its simulated patient and start, the safety rule and the limits in force, the
// profile and its hash, the channels. Only how the run was driven may differ, and does: the GUI
// waits for Start and runs until Stop, the CLI drives from the first cycle for its duration.
#include <QFile>
#include <QTemporaryDir>
#include <QtTest>

#include <nlohmann/json.hpp>

#include "app/gui/gui_app.h"
#include "app/session/run_request.h"
#include "core/model/units.h"
#include "core/store/session_review.h"
#include "tests/support/run_process.h"
#include "ui/main_window.h"
#include "ui/therapy_controls.h"

namespace hybridarm::ui {

class SessionAdaptersTest : public QObject {
  Q_OBJECT

 private slots:
  void theGuiAndTheCliLeaveTheSameRecordForTheSameSession();
  void aDatabaseOthersMayReadIsWarnedOfInTheWindow();
};

namespace {

/// The CLI's robot-in-charge sweep of 10 deg with a relaxed arm, as `run` builds it.
app::RunRequest cliRequest() {
  app::RunRequest r;
  r.mode = app::RunMode::kRobot;
  r.patient = app::PatientKind::kRelaxedArm;
  r.qm_rad = core::degToRad(10.0);
  return r;
}

core::SessionDetails onlySession(const QString& path) {
  const auto review = core::SessionReview::open(path.toStdString());
  const auto sessions = review->listSessions();
  if (sessions.size() != 1)
    throw std::runtime_error("expected one session in " + path.toStdString());
  return review->session(sessions.front().id);
}

std::vector<std::string> channelNames(const QString& path) {
  const auto review = core::SessionReview::open(path.toStdString());
  std::vector<std::string> names;
  for (const auto& c : review->channels(review->listSessions().front().id)) names.push_back(c.name);
  return names;
}

}  // namespace

void SessionAdaptersTest::theGuiAndTheCliLeaveTheSameRecordForTheSameSession() {
  QTemporaryDir dir;
  QVERIFY(dir.isValid());
  const QString gui_db = dir.filePath(QStringLiteral("gui.sqlite"));
  const QString cli_db = dir.filePath(QStringLiteral("cli.sqlite"));
  {
    ProfileChoice profile{core::defaultProfile(), QStringLiteral("built-in paper-j2"),
                          std::string(core::defaultProfileText())};
    app::GuiApp gui(std::move(profile), gui_db.toStdString());
    core::PatientInfo patient;
    patient.code = "P-SAME";
    QString why;
    QVERIFY2(gui.database().createPatient(patient, &why), qPrintable(why));
    const auto found = gui.database().store()->findPatient("P-SAME");
    QVERIFY(found.has_value());
    SessionSetup setup{found->id, QStringLiteral("P-SAME"), QStringLiteral("Dr. Same"),
                       core::SimulatedPatientKind::kRelaxedArm, core::DeviceKind::kSimulated};
    SessionController& c = gui.controller();
    const auto refused = c.start(setup, app::controllerConfigFor(cliRequest()));
    QVERIFY2(!refused.has_value(), qPrintable(refused.value_or(QString())));
    QTRY_VERIFY_WITH_TIMEOUT(gui.adapter().samplesDrained() > 300, 20000);
    c.stop();
    QTRY_VERIFY_WITH_TIMEOUT(c.phase() == SessionPhase::kIdle, 10000);
  }
  const auto cli =
      test::runProcess({HYBRIDARM_CLI, "run", "--mode", "robot", "--patient", "passive", "--qm",
                        "10", "--realtime", "--duration", "0.3", "--db", cli_db.toStdString(),
                        "--patient-code", "P-SAME", "--therapist", "Dr. Same"});
  QVERIFY2(cli.exit_code == 0, cli.err.c_str());

  const core::SessionDetails g = onlySession(gui_db);
  const core::SessionDetails l = onlySession(cli_db);
  const nlohmann::json gp = nlohmann::json::parse(g.parameters_json);
  const nlohmann::json lp = nlohmann::json::parse(l.parameters_json);
  for (const char* section : {"controller", "device", "safety", "profile"}) {
    QVERIFY2(gp[section] == lp[section],
             qPrintable(QStringLiteral("%1 differs:\nGUI %2\nCLI %3")
                            .arg(QString::fromLatin1(section),
                                 QString::fromStdString(gp[section].dump()),
                                 QString::fromStdString(lp[section].dump()))));
  }
  QCOMPARE(gp["run"]["clock"], lp["run"]["clock"]);
  QCOMPARE(gp["run"]["control_period_s"], lp["run"]["control_period_s"]);
  QVERIFY(gp["run"]["duration_s"].is_null());  // until Stop
  QCOMPARE(lp["run"]["duration_s"].get<double>(), 0.3);
  QCOMPARE(g.safety_limits_json, l.safety_limits_json);
  QVERIFY(!g.safety_limits_json.empty());
  QCOMPARE(g.profile_sha256, l.profile_sha256);
  QCOMPARE(g.profile_json, l.profile_json);
  QCOMPARE(g.summary.device_kind, l.summary.device_kind);
  QCOMPARE(g.summary.mode, l.summary.mode);
  QCOMPARE(g.summary.rate_hz, l.summary.rate_hz);
  QCOMPARE(g.summary.therapist, l.summary.therapist);
  QCOMPARE(channelNames(gui_db), channelNames(cli_db));
}

// #18: the GUI says, as the CLI does, when patient data is open to other users.
void SessionAdaptersTest::aDatabaseOthersMayReadIsWarnedOfInTheWindow() {
  QTemporaryDir dir;
  QVERIFY(dir.isValid());
  const QString db = dir.filePath(QStringLiteral("clinic.sqlite"));
  const auto profile = [] {
    return ProfileChoice{core::defaultProfile(), QStringLiteral("built-in paper-j2"),
                         std::string(core::defaultProfileText())};
  };
  {
    app::GuiApp gui(profile(), db.toStdString());
    QVERIFY(gui.database().permissionWarnings().isEmpty());  // new, in QTemporaryDir's 0700
    QVERIFY(!gui.window().therapyControls()->noticeText().contains(QStringLiteral("chmod")));
  }
  QVERIFY(QFile::setPermissions(db, QFileDevice::ReadOwner | QFileDevice::WriteOwner |
                                        QFileDevice::ReadGroup | QFileDevice::ReadOther));
  app::GuiApp gui(profile(), db.toStdString());
  QCOMPARE(gui.database().permissionWarnings().size(), 1);
  const QString notice = gui.window().therapyControls()->noticeText();
  QVERIFY2(notice.contains(db + QStringLiteral(" holds patient data but has mode 0644")),
           qPrintable(notice));
  QVERIFY2(notice.contains(QStringLiteral("chmod 600")), qPrintable(notice));
}

}  // namespace hybridarm::ui

QTEST_MAIN(hybridarm::ui::SessionAdaptersTest)
#include "session_adapters_test.moc"
