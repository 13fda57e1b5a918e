// #17: the review plot draws what the store holds. A robot-in-charge chirp (the paper's sweep,
// recorded on the simulation clock as `hybridarm-cli run --mode robot --duration 7
// --velocity-limit 6.5 --db` records it) is opened in the review tab; for the angle, every pixel
// column of the plot must be drawn as exactly the min..max of the raw samples in that column's
// time span, at the window's first size, after a resize and after a zoom. The drawn points are
// read back from the graph and placed in columns by the axis (as the screen shows them); the raw
// samples come from the bit-exact load, not from the decimation under test.
#include <QDir>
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
#include "ui/review_panel.h"
#include "ui/review_plot.h"
#include "ui/session_database.h"
#include "ui/session_list_model.h"

namespace hybridarm::ui {

class ReviewTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase();
  void everyPixelColumnIsTheMinAndMaxOfItsSamples();
  void theListTheSummaryAndTheCliShowTheSessionsOwnDuration();
  void theCliRunSessionsShowAndTheReviewPrintTheSameFigures();

 private:
  QTemporaryDir dir_;
  QString db_path_;
  std::int64_t session_id_ = 0;
};

namespace {

constexpr auto kAngle = "J2.q";

/// The paper's chirp, robot in charge, 7 s on the simulation clock, recorded in `db`.
std::int64_t recordChirp(const std::string& db) {
  auto store = core::SessionStore::open(db);
  core::PatientInfo patient;
  patient.code = "P-CHIRP";
  const std::int64_t patient_id = store->createPatient(patient);
  app::RunRequest run;
  run.mode = app::RunMode::kRobot;
  run.duration_s = 7.0;
  run.velocity_limit_rad_s = 6.5;
  core::SessionRequest request = app::sessionRequestFor(
      run, core::defaultProfile(), std::string(core::defaultProfileText()), "built-in paper-j2");
  request.record = {store.get(), patient_id, "Dr. Chirp"};
  app::DevicePlantFactory factory;
  auto session = core::TherapySession::open(std::move(request), factory);
  (void)session->run([](const core::TelemetrySample&) {});
  return session->sessionId();
}

struct Extent {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
};

QCPGraph* graphOf(QCustomPlot* plot, const QString& channel) {
  for (int i = 0; i < plot->graphCount(); ++i) {
    if (plot->graph(i)->property("channel").toString() == channel) return plot->graph(i);
  }
  return nullptr;
}

/// True once the plot's last load is of one bucket per pixel column of what the axis shows now.
bool columnsLoaded(const ReviewPlot& plot) {
  const QCPAxisRect* rect = plot.plot()->axisRect(0);
  const QCPRange x = rect->axis(QCPAxis::atBottom)->range();
  const core::BucketGrid& g = plot.loadedGrid();
  const double from_ns = static_cast<double>(plot.originNs()) + x.lower * 1e9;
  return static_cast<int>(g.count) == rect->width() &&
         std::abs(static_cast<double>(g.from_ns) - from_ns) <= 1.0 &&
         std::abs(g.bucket_ns * static_cast<double>(g.count) - x.size() * 1e9) <= 1e-3;
}

/// The raw min/max of the angle in degrees per column of `grid` (whose columns columnsLoaded()
/// checked against the axis).
std::map<int, Extent> rawColumns(const core::RawSeries& raw, const core::BucketGrid& grid) {
  std::map<int, Extent> columns;
  for (std::size_t i = 0; i < raw.t_ns.size(); ++i) {
    const std::size_t c = grid.indexOf(raw.t_ns[i]);
    const double v = raw.channels[0].value(i);
    if (c < grid.count && !std::isnan(v)) columns[static_cast<int>(c)].add(v * core::radToDeg(1.0));
  }
  return columns;
}

/// The drawn points per pixel column of the axis rect, as the screen places them.
std::map<int, Extent> drawnColumns(const QCustomPlot& plot, QCPGraph& graph) {
  const QCPAxisRect* rect = plot.axisRect(0);
  std::map<int, Extent> columns;
  for (auto it = graph.data()->constBegin(); it != graph.data()->constEnd(); ++it) {
    const double px = graph.keyAxis()->coordToPixel(it->key) - rect->left();
    columns[static_cast<int>(std::floor(px))].add(it->value);
  }
  return columns;
}

QString compareColumns(const std::map<int, Extent>& raw, const std::map<int, Extent>& drawn) {
  for (const auto& [c, e] : drawn) {
    if (raw.find(c) == raw.end()) return QStringLiteral("column %1 drawn without samples").arg(c);
  }
  for (const auto& [c, e] : raw) {
    const auto d = drawn.find(c);
    if (d == drawn.end()) return QStringLiteral("column %1 has samples but nothing drawn").arg(c);
    if (d->second.lo != e.lo || d->second.hi != e.hi) {
      return QStringLiteral("column %1 drawn %2..%3 deg, samples %4..%5 deg")
          .arg(c)
          .arg(d->second.lo, 0, 'g', 17)
          .arg(d->second.hi, 0, 'g', 17)
          .arg(e.lo, 0, 'g', 17)
          .arg(e.hi, 0, 'g', 17);
    }
  }
  return {};
}

}  // namespace

void ReviewTest::initTestCase() {
  QVERIFY(dir_.isValid());
  db_path_ = dir_.filePath(QStringLiteral("chirp.sqlite"));
  session_id_ = recordChirp(db_path_.toStdString());
  QVERIFY(session_id_ > 0);
}

void ReviewTest::everyPixelColumnIsTheMinAndMaxOfItsSamples() {
  SessionDatabase database(db_path_.toStdString());
  QVERIFY2(database.available(), qPrintable(database.error()));
  const std::vector<std::string> names{kAngle};
  const core::RawSeries raw = database.review()->loadRaw(session_id_, names);
  QVERIFY(raw.t_ns.size() >= 6900);  // 7 s at 1 kHz
  ReviewPanel panel(database);
  panel.resize(1280, 800);
  panel.show();
  QVERIFY(QTest::qWaitForWindowExposed(&panel));
  QVERIFY(panel.openSession(session_id_));
  ReviewPlot& plot = *panel.reviewPlot();
  QCPGraph* angle = graphOf(plot.plot(), QString::fromLatin1(kAngle));
  QVERIFY(angle != nullptr);

  const auto check = [&](const char* when) {
    QTRY_VERIFY_WITH_TIMEOUT(columnsLoaded(plot), 10000);
    const auto rawc = rawColumns(raw, plot.loadedGrid());
    // Sampled at 1 kHz, every column wider than 1.5 ms holds samples (but the first and the last
    // of the session's span may be cut).
    if (plot.loadedGrid().bucket_ns > 1.5e6)
      QVERIFY2(rawc.size() + 2 >= plot.loadedGrid().count, when);
    const QString wrong = compareColumns(rawc, drawnColumns(*plot.plot(), *angle));
    QVERIFY2(wrong.isEmpty(), qPrintable(QStringLiteral("%1: %2").arg(when, wrong)));
  };
  check("at the first size");
  if (QTest::currentTestFailed()) return;
  const int width_before = plot.plot()->axisRect(0)->width();

  panel.resize(1600, 900);
  QTRY_VERIFY_WITH_TIMEOUT(plot.plot()->axisRect(0)->width() != width_before, 10000);
  check("after a resize");
  if (QTest::currentTestFailed()) return;

  // The mouse wheel's zoom: QCPAxisRect::wheelEvent scales the range about the cursor.
  QCPAxis* time = plot.plot()->axisRect(0)->axis(QCPAxis::atBottom);
  time->scaleRange(0.15, 3.3);
  check("after a zoom");
  if (QTest::currentTestFailed()) return;
  time->moveRange(0.37);  // a drag
  check("after a pan");
  if (QTest::currentTestFailed()) return;

  const QString artifacts = QStringLiteral(HYBRIDARM_TEST_ARTIFACTS);
  QVERIFY(QDir().mkpath(artifacts));
  time->setRange(0.0, 7.0);
  QTRY_VERIFY_WITH_TIMEOUT(columnsLoaded(plot), 10000);
  QVERIFY(panel.grab().save(artifacts + QStringLiteral("/review-plot-chirp.png")));
}

// #17: the review list showed 0:00 for sessions on the simulation clock (it took the wall clock's
// start and end, a fraction of a second apart), the summary 7.0 s. All now show
// core::sessionDurationS: cycles over the rate.
void ReviewTest::theListTheSummaryAndTheCliShowTheSessionsOwnDuration() {
  SessionDatabase database(db_path_.toStdString());
  QVERIFY2(database.available(), qPrintable(database.error()));
  const core::SessionSummary stored = database.review()->session(session_id_).summary;
  const double duration_s = core::sessionDurationS(stored);
  QVERIFY2(duration_s >= 7.0 && duration_s < 7.5, qPrintable(QString::number(duration_s)));
  QVERIFY(*stored.ended_unix_ns - stored.started_unix_ns < 7'000'000'000);  // faster than time

  ReviewPanel panel(database);
  QVERIFY(panel.openSession(session_id_));
  QSignalSpy ready(&panel, &ReviewPanel::summaryReady);
  QVERIFY(ready.wait(20000));
  QCOMPARE(panel.summary()->duration_s, duration_s);
  const QString summary_line = panel.summaryText().section(QLatin1Char('\n'), 0, 0);
  QCOMPARE(summary_line, QStringLiteral("%1 s").arg(QLocale().toString(duration_s, 'f', 1)));
  const int row = panel.model()->rowOf(session_id_);
  QCOMPARE(panel.model()->index(row, SessionListModel::kDuration).data().toString(),
           QStringLiteral("0:07"));

  const auto list =
      test::runProcess({HYBRIDARM_CLI, "sessions", "list", "--db", db_path_.toStdString()});
  QVERIFY2(list.exit_code == 0, list.err.c_str());
  QVERIFY2(list.out.find("00:00:07") != std::string::npos, list.out.c_str());
}

namespace {

/// The captures of `pattern` in `text`, or an empty list.
QStringList figuresIn(const QString& text, const QString& pattern) {
  const QRegularExpressionMatch m = QRegularExpression(pattern).match(text);
  return m.hasMatch() ? m.capturedTexts().mid(1) : QStringList{};
}

}  // namespace

// #17: for the same session, `hybridarm-cli run` printed a pneumatic share of 89 % and the review
// 78 % (an RMS share against sum |Qp| / (sum |Qp| + sum |Qe|)). Each figure has one definition
// now (core/analysis/summary_figures.h): the run's output, `sessions show` and the review's
// summary print the same numbers for the session the run recorded.
void ReviewTest::theCliRunSessionsShowAndTheReviewPrintTheSameFigures() {
  const std::string db = dir_.filePath(QStringLiteral("cli.sqlite")).toStdString();
  const auto run = test::runProcess({HYBRIDARM_CLI, "run", "--mode", "robot", "--duration", "7",
                                     "--velocity-limit", "6.5", "--db", db});
  QVERIFY2(run.exit_code == 0, run.err.c_str());
  const auto show = test::runProcess({HYBRIDARM_CLI, "sessions", "show", "1", "--db", db});
  QVERIFY2(show.exit_code == 0, show.err.c_str());

  SessionDatabase database(db);
  QVERIFY2(database.available(), qPrintable(database.error()));
  ReviewPanel panel(database);
  QSignalSpy ready(&panel, &ReviewPanel::summaryReady);
  QVERIFY(panel.openSession(1));
  QVERIFY(ready.wait(20000));
  const QStringList review = panel.summaryText().split(QLatin1Char('\n'));
  QCOMPARE(review.size(), 7);

  const QString n = QStringLiteral("(-?[0-9]+\\.[0-9]+)");
  struct Figure {
    const char* what;
    QString cli;     // in the run's and in sessions show's output
    QString review;  // in the review's line
    int line;
  };
  const std::vector<Figure> figures{
      {"range", QStringLiteral("range reached: %1 \\.\\. %1 deg").arg(n),
       QStringLiteral("^%1° – %1°").arg(n), 1},
      {"Qh", QStringLiteral("Qh \\(simulated\\): peak %1 N m, RMS %1 N m").arg(n),
       QStringLiteral("^peak %1 N·m, RMS %1 N·m \\(simulated\\)").arg(n), 2},
      {"Qm", QStringLiteral("motor torque Qm: peak %1 N m").arg(n),
       QStringLiteral("^%1 N·m").arg(n), 3},
      {"pneumatic share", QStringLiteral("pneumatic share %1 %").arg(n),
       QStringLiteral("^%1 % of the joint torque").arg(n), 4},
  };
  const QString run_out = QString::fromStdString(run.out);
  const QString show_out = QString::fromStdString(show.out);
  for (const Figure& f : figures) {
    const QStringList from_run = figuresIn(run_out, f.cli);
    QVERIFY2(!from_run.isEmpty(), qPrintable(QStringLiteral("%1 in:\n%2").arg(f.what, run_out)));
    QCOMPARE(figuresIn(show_out, f.cli), from_run);
    QCOMPARE(figuresIn(review[f.line], f.review), from_run);
  }
  QVERIFY2(show_out.contains(QStringLiteral("duration: 7.")), qPrintable(show_out));
  // The device's share of the work: `sessions show` and the review (run prints none of it).
  const QStringList share = figuresIn(
      show_out,
      QStringLiteral("device's share of the work: %1 % \\(device %1 J, patient %1 J\\)").arg(n));
  QVERIFY2(!share.isEmpty(), qPrintable(show_out));
  QCOMPARE(figuresIn(review[5], QStringLiteral("^%1 % \\(device %1 J, patient %1 J\\)").arg(n)),
           share);
}

}  // namespace hybridarm::ui

QTEST_MAIN(hybridarm::ui::ReviewTest)
#include "review_test.moc"
