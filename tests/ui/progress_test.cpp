// #17: a patient's progress in the GUI. Three sessions of one patient recorded on the simulation
// clock by the session service; the Progress view's table holds core::patientProgress's rows, the
// trend draws exactly each row's value of the chosen column, and the overlay draws each session's
// min and max of the raw samples (loadRaw, not the decimation under test) in every bucket.
#include <QDir>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QtTest>

#include <qcustomplot.h>

#include <cmath>
#include <limits>

#include "app/session/device_plant_factory.h"
#include "app/session/run_request.h"
#include "core/model/units.h"
#include "core/profile/device_profile.h"
#include "core/session/therapy_session.h"
#include "core/store/patient_progress.h"
#include "core/store/session_review.h"
#include "core/store/session_store.h"
#include "ui/progress_panel.h"
#include "ui/progress_plots.h"
#include "ui/session_database.h"

namespace hybridarm::ui {

class ProgressTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase();
  void theTableHoldsTheRowsAndTheTrendDrawsTheirValues();
  void theOverlayDrawsEachBucketsMinAndMaxOfTheSamples();

 private:
  QTemporaryDir dir_;
  QString db_path_;
  std::vector<std::int64_t> ids_;
};

namespace {

constexpr auto kPatient = "P-TREND";

std::int64_t record(core::SessionStore& store, std::int64_t patient, app::RunMode mode,
                    double qm_deg) {
  app::RunRequest run;
  run.mode = mode;
  run.duration_s = 4.0;
  run.sweep_duration_s = 2.0;
  run.qm_rad = qm_deg / core::radToDeg(1.0);
  run.velocity_limit_rad_s = 6.5;
  core::SessionRequest request = app::sessionRequestFor(
      run, core::defaultProfile(), std::string(core::defaultProfileText()), "built-in paper-j2");
  request.record = {&store, patient, "Dr. Trend"};
  app::DevicePlantFactory factory;
  auto session = core::TherapySession::open(std::move(request), factory);
  (void)session->run([](const core::TelemetrySample&) {});
  return session->sessionId();
}

}  // namespace

void ProgressTest::initTestCase() {
  QVERIFY(dir_.isValid());
  db_path_ = dir_.filePath(QStringLiteral("progress.sqlite"));
  auto store = core::SessionStore::open(db_path_.toStdString());
  core::PatientInfo p;
  p.code = kPatient;
  p.name = "Berta Example";
  const std::int64_t patient = store->createPatient(p);
  // A growing range, as a course of therapy would show it.
  ids_.push_back(record(*store, patient, app::RunMode::kRobot, 20.0));
  ids_.push_back(record(*store, patient, app::RunMode::kRobot, 30.0));
  ids_.push_back(record(*store, patient, app::RunMode::kPatient, 40.0));
  core::PatientInfo other;
  other.code = "P-OTHER";
  (void)store->createPatient(other);
}

void ProgressTest::theTableHoldsTheRowsAndTheTrendDrawsTheirValues() {
  SessionDatabase database(db_path_.toStdString());
  QVERIFY2(database.available(), qPrintable(database.error()));
  const std::vector<core::ProgressRow> expected =
      core::patientProgress(*database.review(), kPatient);
  QCOMPARE(expected.size(), std::size_t{3});
  ProgressPanel panel(database);
  panel.resize(1400, 900);
  panel.show();
  QVERIFY(QTest::qWaitForWindowExposed(&panel));
  QSignalSpy ready(&panel, &ProgressPanel::rowsReady);
  QVERIFY(panel.showPatient(QString::fromLatin1(kPatient)));
  QTRY_VERIFY_WITH_TIMEOUT(!ready.isEmpty() && ready.last().at(0).toString() == kPatient, 30000);
  QCOMPARE(panel.rows().size(), expected.size());
  QCOMPARE(panel.table()->rowCount(), 3);
  for (int r = 0; r < 3; ++r) {
    const auto& row = expected[static_cast<std::size_t>(r)];
    QCOMPARE(panel.rows()[static_cast<std::size_t>(r)].session_id,
             ids_[static_cast<std::size_t>(r)]);
    QCOMPARE(panel.table()->item(r, 0)->text(), QString::number(row.session_id));
    QCOMPARE(
        panel.table()->item(r, 4)->text(),
        QLocale().toString(core::progressValue(row, core::ProgressColumn::kRangeOfMotion), 'f', 2));
  }
  for (int c = 0; c < core::kProgressColumnCount; ++c) {
    const auto column = static_cast<core::ProgressColumn>(c);
    panel.setTrendColumn(column);
    QCPGraph* trend = panel.trendPlot()->graph(0);
    QVERIFY(trend != nullptr);
    int drawn = 0;
    for (std::size_t r = 0; r < expected.size(); ++r) {
      const double v = core::progressValue(expected[r], column);
      if (!std::isfinite(v)) continue;
      QVERIFY2(drawn < trend->dataCount(), core::progressColumnName(column).data());
      const auto point = trend->data()->at(drawn++);
      QCOMPARE(point->key, static_cast<double>(r + 1));
      QCOMPARE(point->value, v);
    }
    QCOMPARE(trend->dataCount(), drawn);
  }
  // The range grew from session to session: the trend rises.
  panel.setTrendColumn(core::ProgressColumn::kRangeOfMotion);
  const auto* range = panel.trendPlot()->graph(0)->data().data();
  QVERIFY(range->at(0)->value < range->at(1)->value);
  QVERIFY(range->at(1)->value < range->at(2)->value);

  panel.setOverlay(ids_.front(), ids_.back(), 0);
  const QString artifacts = QStringLiteral(HYBRIDARM_TEST_ARTIFACTS);
  QVERIFY(QDir().mkpath(artifacts));
  QVERIFY(panel.grab().save(artifacts + QStringLiteral("/progress-view.png")));
}

void ProgressTest::theOverlayDrawsEachBucketsMinAndMaxOfTheSamples() {
  SessionDatabase database(db_path_.toStdString());
  QVERIFY2(database.available(), qPrintable(database.error()));
  ProgressPanel panel(database);
  QSignalSpy ready(&panel, &ProgressPanel::rowsReady);
  QVERIFY(panel.showPatient(QString::fromLatin1(kPatient)));
  QTRY_VERIFY_WITH_TIMEOUT(!ready.isEmpty() && ready.last().at(0).toString() == kPatient, 30000);
  for (int channel = 0; channel < 2; ++channel) {
    panel.setOverlay(ids_[0], ids_[2], channel);
    QCustomPlot* plot = panel.overlayPlot();
    QCOMPARE(plot->graphCount(), 2);
    const std::string name =
        std::string("J2.") + overlayChannels()[static_cast<std::size_t>(channel)].suffix;
    for (int g = 0; g < 2; ++g) {
      QCPGraph* graph = plot->graph(g);
      const std::int64_t id = graph->property("session").value<qint64>();
      QCOMPARE(id, ids_[g == 0 ? 0 : 2]);
      const std::vector<std::string> names{name};
      const core::RawSeries raw = database.review()->loadRaw(id, names);
      const auto span = database.review()->sampleSpan(id);
      QVERIFY(span.has_value());
      const core::BucketGrid grid =
          core::BucketGrid::spanning(span->from_ns, span->to_ns, kOverlayBuckets);
      std::vector<double> lo(grid.count, std::numeric_limits<double>::infinity());
      std::vector<double> hi(grid.count, -std::numeric_limits<double>::infinity());
      const double factor = channel == 0 ? core::radToDeg(1.0) : 1.0;
      for (std::size_t i = 0; i < raw.t_ns.size(); ++i) {
        const std::size_t b = grid.indexOf(raw.t_ns[i]);
        QVERIFY(b < grid.count);
        lo[b] = std::min(lo[b], raw.channels[0].value(i) * factor);
        hi[b] = std::max(hi[b], raw.channels[0].value(i) * factor);
      }
      // Expected: each bucket with samples as its min, then its max where it differs, at its
      // centre on the time within the session.
      int at = 0;
      for (std::size_t b = 0; b < grid.count; ++b) {
        if (!std::isfinite(lo[b])) continue;
        const double t_s = (static_cast<double>(b) + 0.5) * grid.bucket_ns * 1e-9;
        for (const double v : {lo[b], hi[b]}) {
          QVERIFY2(at < graph->dataCount(), qPrintable(QStringLiteral("bucket %1").arg(b)));
          const auto point = graph->data()->at(at++);
          QVERIFY2(std::abs(point->key - t_s) < 1e-9,
                   qPrintable(QStringLiteral("bucket %1").arg(b)));
          QCOMPARE(point->value, v);
          if (lo[b] == hi[b]) break;
        }
      }
      QCOMPARE(graph->dataCount(), at);
    }
  }
}

}  // namespace hybridarm::ui

QTEST_MAIN(hybridarm::ui::ProgressTest)
#include "progress_test.moc"
