// #17: a session's report (PDF) and plots drawn with the review's code, from the CLI and the
// review. A robot-in-charge chirp of a patient with a name, recorded on the simulation clock:
// pdftotext (poppler, an independent reader) of `sessions report` holds every figure line
// `sessions show` prints and the name only with --with-name; pdftoppm renders its pages into
// the test artifacts; `sessions plot --out FILE.png` is the drawing whose every pixel column is
// the min..max of the raw samples in its span (the review test's check), and refuses bad
// channels, ranges and suffixes by name; the review's Report… dialog and its report.
#include <QDir>
#include <QImage>
#include <QLineEdit>
#include <QRegularExpression>
#include <QTemporaryDir>
#include <QtTest>

#include <qcustomplot.h>

#include <cmath>
#include <limits>
#include <map>

#include "app/session/device_plant_factory.h"
#include "app/session/run_request.h"
#include "core/model/units.h"
#include "core/profile/device_profile.h"
#include "core/session/therapy_session.h"
#include "core/store/session_review.h"
#include "core/store/session_store.h"
#include "tests/support/run_process.h"
#include "ui/report_dialog.h"
#include "ui/review_panel.h"
#include "ui/session_database.h"
#include "ui/stored_session_plot.h"

namespace hybridarm::ui {

class SessionReportTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase();
  void theReportHoldsTheFiguresOfSessionsShowAndTheNameOnlyWhenAsked();
  void theCliPlotIsTheReviewsDrawingOfEveryPixelColumn();
  void theCliPlotRefusesBadChannelsRangesAndSuffixes();
  void theReportDialogChoosesAPdfAndTheNameOnlyWhereOneIsRecorded();
  void theReviewWritesTheReportOfTheOpenSession();

 private:
  QString db() const { return db_path_; }
  QTemporaryDir dir_;
  QString db_path_;
  std::int64_t named_ = 0;    // a patient with a name
  std::int64_t unnamed_ = 0;  // a patient with a code only
};

namespace {

constexpr auto kName = "Anna Beispiel";

std::int64_t recordChirp(core::SessionStore& store, std::int64_t patient) {
  app::RunRequest run;
  run.mode = app::RunMode::kRobot;
  run.duration_s = 7.0;
  run.velocity_limit_rad_s = 6.5;
  core::SessionRequest request = app::sessionRequestFor(
      run, core::defaultProfile(), std::string(core::defaultProfileText()), "built-in paper-j2");
  request.record = {&store, patient, "Dr. Report"};
  app::DevicePlantFactory factory;
  auto session = core::TherapySession::open(std::move(request), factory);
  (void)session->run([](const core::TelemetrySample&) {});
  return session->sessionId();
}

test::ProcessResult cli(std::vector<std::string> args) {
  args.insert(args.begin(), HYBRIDARM_CLI);
  return test::runProcess(args);
}

/// pdftotext's text of `pdf` with every run of white space one space (it breaks long lines) and
/// its ligatures undone.
QString pdfText(const QString& pdf) {
  const auto r = test::runProcess({HYBRIDARM_PDFTOTEXT, pdf.toStdString(), "-"});
  if (r.exit_code != 0) return QStringLiteral("pdftotext failed: ") + QString::fromStdString(r.err);
  QString text = QString::fromStdString(r.out);
  text.replace(QChar(0xFB00), QStringLiteral("ff"))
      .replace(QChar(0xFB01), QStringLiteral("fi"))
      .replace(QChar(0xFB02), QStringLiteral("fl"))
      .replace(QChar(0xFB03), QStringLiteral("ffi"))
      .replace(QChar(0xFB04), QStringLiteral("ffl"));
  return text.simplified();
}

/// The lines `sessions show` prints under "figures (...)", each simplified.
QStringList shownFigureLines(const std::string& show) {
  QStringList lines;
  bool in = false;
  for (const QString& line : QString::fromStdString(show).split(QLatin1Char('\n'))) {
    if (line.startsWith(QLatin1String("figures ("))) {
      in = true;
    } else if (in && line.startsWith(QLatin1String("  "))) {
      lines << line.simplified();
    } else if (in) {
      break;
    }
  }
  return lines;
}

}  // namespace

void SessionReportTest::initTestCase() {
  if (std::string(HYBRIDARM_PDFTOTEXT).empty() || std::string(HYBRIDARM_PDFTOPPM).empty())
    QSKIP("pdftotext and pdftoppm (Debian: poppler-utils, installer/setup.sh) are missing");
  QVERIFY(dir_.isValid());
  db_path_ = dir_.filePath(QStringLiteral("report.sqlite"));
  auto store = core::SessionStore::open(db_path_.toStdString());
  core::PatientInfo named;
  named.code = "P-REPORT";
  named.name = kName;
  named_ = recordChirp(*store, store->createPatient(named));
  core::PatientInfo unnamed;
  unnamed.code = "P-CODE";
  unnamed_ = recordChirp(*store, store->createPatient(unnamed));
}

void SessionReportTest::theReportHoldsTheFiguresOfSessionsShowAndTheNameOnlyWhenAsked() {
  const std::string id = std::to_string(named_);
  const auto show = cli({"sessions", "show", id, "--db", db().toStdString()});
  QVERIFY2(show.exit_code == 0, show.err.c_str());
  const QStringList figures = shownFigureLines(show.out);
  QVERIFY2(figures.size() >= 6, show.out.c_str());
  QVERIFY(show.out.find(kName) != std::string::npos);  // show names the patient

  const QString plain = dir_.filePath(QStringLiteral("report.pdf"));
  auto r =
      cli({"sessions", "report", id, "--db", db().toStdString(), "--pdf", plain.toStdString()});
  QVERIFY2(r.exit_code == 0, r.err.c_str());
  QVERIFY2(r.out.find("(pseudonymised)") != std::string::npos, r.out.c_str());
  const QString text = pdfText(plain);
  for (const QString& line : figures)
    QVERIFY2(text.contains(line), qPrintable(QStringLiteral("'%1' not in:\n%2").arg(line, text)));
  for (const char* part : {"P-REPORT", "Dr. Report", "robot_in_charge", "Parameter changes",
                           "controller.stiffness_nm_per_rad", "Events", "sim (sim)"})
    QVERIFY2(text.contains(QLatin1String(part)), part);
  const auto sha = core::SessionReview::open(db().toStdString())->session(named_).profile_sha256;
  QVERIFY(!sha.empty());
  QVERIFY2(QString(text).remove(QLatin1Char(' ')).contains(QString::fromStdString(sha)),
           "profile hash");
  QVERIFY2(!pdfText(plain).contains(QLatin1String("Beispiel")), "a pseudonymised report names");

  const QString with_name = dir_.filePath(QStringLiteral("named.pdf"));
  r = cli({"sessions", "report", id, "--db", db().toStdString(), "--pdf", with_name.toStdString(),
           "--with-name"});
  QVERIFY2(r.exit_code == 0, r.err.c_str());
  QVERIFY(pdfText(with_name).contains(QLatin1String(kName)));
  QCOMPARE(QFileInfo(with_name).permissions() &
               ~(QFile::ReadOwner | QFile::WriteOwner | QFile::ReadUser | QFile::WriteUser),
           QFileDevice::Permissions{});

  // The pages as a person sees them.
  const QString artifacts = QStringLiteral(HYBRIDARM_TEST_ARTIFACTS);
  QVERIFY(QDir().mkpath(artifacts));
  const auto ppm =
      test::runProcess({HYBRIDARM_PDFTOPPM, "-png", "-r", "80", plain.toStdString(),
                        (artifacts + QStringLiteral("/session-report")).toStdString()});
  QVERIFY2(ppm.exit_code == 0, ppm.err.c_str());
  QVERIFY(QImage(artifacts + QStringLiteral("/session-report-1.png")).width() > 500);

  r = cli({"sessions", "report", "999", "--db", db().toStdString(), "--pdf",
           dir_.filePath(QStringLiteral("x.pdf")).toStdString()});
  QCOMPARE(r.exit_code, 1);
  QVERIFY2(r.err.find("no session 999") != std::string::npos, r.err.c_str());
  QVERIFY(!QFile::exists(dir_.filePath(QStringLiteral("x.pdf"))));
  r = cli({"sessions", "report", id, "--db", db().toStdString(), "--pdf", "r.txt"});
  QCOMPARE(r.exit_code, 2);
  QVERIFY2(r.err.find("must end in .pdf") != std::string::npos, r.err.c_str());
  r = cli({"sessions", "report", id, "--db", db().toStdString()});
  QCOMPARE(r.exit_code, 2);
}

namespace {

struct Extent {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
};

}  // namespace

void SessionReportTest::theCliPlotIsTheReviewsDrawingOfEveryPixelColumn() {
  const QString png = dir_.filePath(QStringLiteral("plot.png"));
  const auto r =
      cli({"sessions", "plot", std::to_string(named_), "--db", db().toStdString(), "--channels",
           "J2.q,J2.Qh_estimate", "--from", "1.5", "--to", "4.25", "--out", png.toStdString()});
  QVERIFY2(r.exit_code == 0, r.err.c_str());
  const QImage written(png);
  QCOMPARE(written.size(), QSize(1600, 900));

  // The same request drawn here: the file is this drawing, pixel for pixel.
  auto review = core::SessionReview::open(db().toStdString());
  SessionPlotRequest request;
  request.session_id = named_;
  request.channels = {QStringLiteral("J2.q"), QStringLiteral("J2.Qh_estimate")};
  request.from_s = 1.5;
  request.to_s = 4.25;
  QCustomPlot plot;
  const core::BucketGrid grid = drawStoredSession(plot, *review, request);
  QVERIFY(grid.count > 1000);
  const QString here = dir_.filePath(QStringLiteral("here.png"));
  QString error;
  QVERIFY2(writePlotFile(plot, here, &error), qPrintable(error));
  QVERIFY2(QImage(here).convertToFormat(QImage::Format_RGB32) ==
               written.convertToFormat(QImage::Format_RGB32),
           "the CLI's PNG is not the drawing");

  // Every pixel column of the angle: exactly the raw samples' min..max in its span (deg).
  const QCPAxisRect* rect = plot.axisRect(0);
  QCOMPARE(static_cast<int>(grid.count), rect->width());
  const std::vector<std::string> names{"J2.q"};
  const core::RawSeries raw = review->loadRaw(named_, names);
  std::map<int, Extent> samples;
  for (std::size_t i = 0; i < raw.t_ns.size(); ++i) {
    const std::size_t c = grid.indexOf(raw.t_ns[i]);
    if (c < grid.count)
      samples[static_cast<int>(c)].add(raw.channels[0].value(i) * core::radToDeg(1.0));
  }
  QCPGraph* angle = plot.graph(0);
  QCOMPARE(angle->property("channel").toString(), QStringLiteral("J2.q"));
  std::map<int, Extent> drawn;
  for (auto it = angle->data()->constBegin(); it != angle->data()->constEnd(); ++it) {
    const double px = angle->keyAxis()->coordToPixel(it->key) - rect->left();
    drawn[static_cast<int>(std::floor(px))].add(it->value);
  }
  QCOMPARE(drawn.size(), samples.size());
  for (const auto& [c, e] : samples) {
    QVERIFY2(drawn.count(c) == 1, qPrintable(QStringLiteral("column %1 not drawn").arg(c)));
    QCOMPARE(drawn[c].lo, e.lo);
    QCOMPARE(drawn[c].hi, e.hi);
  }
  const QString artifacts = QStringLiteral(HYBRIDARM_TEST_ARTIFACTS);
  QVERIFY(QDir().mkpath(artifacts));
  QVERIFY(written.save(artifacts + QStringLiteral("/sessions-plot-chirp.png")));

  const QString pdf = dir_.filePath(QStringLiteral("plot.pdf"));
  const auto p = cli({"sessions", "plot", std::to_string(named_), "--db", db().toStdString(),
                      "--channels", "J2.q", "--out", pdf.toStdString()});
  QVERIFY2(p.exit_code == 0, p.err.c_str());
  QFile f(pdf);
  QVERIFY(f.open(QIODevice::ReadOnly));
  QVERIFY(f.read(5) == "%PDF-");
}

void SessionReportTest::theCliPlotRefusesBadChannelsRangesAndSuffixes() {
  const std::string id = std::to_string(named_);
  const std::string out = dir_.filePath(QStringLiteral("bad.png")).toStdString();
  struct Case {
    std::vector<std::string> args;
    int exit_code;
    const char* message;
  };
  const std::vector<Case> cases{
      {{"--channels", "J2.q,J2.nope", "--out", out}, 1, "has no channel 'J2.nope'"},
      {{"--channels", "J2.q", "--from", "5", "--to", "2", "--out", out},
       2,
       "--from must be before --to"},
      {{"--channels", "J2.q", "--from", "-1", "--out", out}, 2, "is not a time of the session"},
      {{"--channels", "J2.q", "--from", "abc", "--out", out}, 2, "is not a number"},
      {{"--channels", "J2.q", "--from", "100", "--out", out}, 1, "does not overlap session"},
      {{"--channels", "J2.q", "--out", "plot.jpg"}, 2, "must end in .png or .pdf"},
      {{"--channels", "J2.q"}, 2, "--out FILE is required"},
      {{"--out", out}, 2, "--channels A,B,... is required"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args{"sessions", "plot", id, "--db", db().toStdString()};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const auto r = cli(args);
    QVERIFY2(r.exit_code == c.exit_code, (c.message + std::string(": ") + r.err).c_str());
    QVERIFY2(r.err.find(c.message) != std::string::npos, r.err.c_str());
  }
  QVERIFY(!QFile::exists(QString::fromStdString(out)));
}

void SessionReportTest::theReportDialogChoosesAPdfAndTheNameOnlyWhereOneIsRecorded() {
  ReportDialog named(named_, true, dir_.path());
  QCOMPARE(named.path(), dir_.filePath(QStringLiteral("session-%1-report.pdf").arg(named_)));
  QVERIFY(named.problem().isEmpty());
  QVERIFY(named.okButton()->isEnabled());
  QVERIFY(!named.withName());  // pseudonymised unless asked
  named.withNameBox()->setChecked(true);
  QVERIFY(named.withName());
  named.pathEdit()->setText(dir_.filePath(QStringLiteral("for-the-file")));
  QCOMPARE(named.path(), dir_.filePath(QStringLiteral("for-the-file.pdf")));
  named.pathEdit()->setText(dir_.filePath(QStringLiteral("notes.txt")));
  QVERIFY(named.problem().contains(QLatin1String(".pdf")));
  QVERIFY(!named.okButton()->isEnabled());
  named.pathEdit()->setText(dir_.filePath(QStringLiteral("missing/r.pdf")));
  QVERIFY(named.problem().contains(QLatin1String("does not exist")));
  named.pathEdit()->clear();
  QVERIFY(!named.problem().isEmpty());

  ReportDialog unnamed(unnamed_, false, dir_.path());
  QVERIFY(!unnamed.withNameBox()->isEnabled());
  unnamed.withNameBox()->setChecked(true);
  QVERIFY(!unnamed.withName());
}

void SessionReportTest::theReviewWritesTheReportOfTheOpenSession() {
  SessionDatabase database(db().toStdString());
  QVERIFY2(database.available(), qPrintable(database.error()));
  ReviewPanel panel(database);
  QVERIFY(panel.openSession(named_));
  QVERIFY(panel.openPatientHasName());
  QSignalSpy done(&panel, &ReviewPanel::exportFinished);
  const QString path = dir_.filePath(QStringLiteral("review.pdf"));
  panel.writeReport(path, false);
  QTRY_VERIFY_WITH_TIMEOUT(!done.isEmpty(), 30000);
  QVERIFY2(done.last().at(0).toBool(), qPrintable(done.last().at(1).toString()));
  const auto show = cli({"sessions", "show", std::to_string(named_), "--db", db().toStdString()});
  const QString text = pdfText(path);
  for (const QString& line : shownFigureLines(show.out))
    QVERIFY2(text.contains(line), qPrintable(line));
  QVERIFY(!text.contains(QLatin1String("Beispiel")));
  QVERIFY(panel.openSession(unnamed_));
  QVERIFY(!panel.openPatientHasName());
}

}  // namespace hybridarm::ui

QTEST_MAIN(hybridarm::ui::SessionReportTest)
#include "session_report_test.moc"
