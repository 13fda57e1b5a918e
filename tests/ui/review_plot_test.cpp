// #17: the review plot draws what the store holds. A robot-in-charge chirp (the paper's sweep,
// recorded on the simulation clock as `hybridarm-cli run --mode robot --duration 7
// --velocity-limit 6.5 --db` records it) is opened in the review tab; for the angle, every pixel
// column of the plot must be drawn as exactly the min..max of the raw samples in that column's
// time span, at the window's first size, after a resize and after a zoom. The drawn points are
// read back from the graph and placed in columns by the axis (as the screen shows them); the raw
// samples come from the bit-exact load, not from the decimation under test.
#include <QDir>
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
#include "ui/review_panel.h"
#include "ui/review_plot.h"
#include "ui/session_database.h"

namespace hybridarm::ui {

class ReviewPlotTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase();
  void everyPixelColumnIsTheMinAndMaxOfItsSamples();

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

void ReviewPlotTest::initTestCase() {
  QVERIFY(dir_.isValid());
  db_path_ = dir_.filePath(QStringLiteral("chirp.sqlite"));
  session_id_ = recordChirp(db_path_.toStdString());
  QVERIFY(session_id_ > 0);
}

void ReviewPlotTest::everyPixelColumnIsTheMinAndMaxOfItsSamples() {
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

}  // namespace hybridarm::ui

QTEST_MAIN(hybridarm::ui::ReviewPlotTest)
#include "review_plot_test.moc"
