// The UI's figures (issue #6): live-plot frame time with every trace on (target <= 4 ms), launch
// to a ready window (target <= 1 s), GUI thread CPU with 1 kHz telemetry flowing (target <= 25 %
// of one core). Run: QT_QPA_PLATFORM=offscreen build/<dir>/bench/ui/ui_bench
#include <benchmark/benchmark.h>

#include <QApplication>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTimer>

#include <qcustomplot.h>

#include <ctime>
#include <vector>

#include "app/gui/gui_app.h"
#include "core/store/testing/synthetic_telemetry.h"
#include "ui/live_plot_panel.h"
#include "ui/session_bar.h"
#include "ui/therapy_page.h"

namespace {

using hybridarm::core::TelemetrySample;
using hybridarm::ui::LivePlotPanel;

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

std::vector<TelemetrySample> synthetic(std::uint64_t from, std::size_t n) {
  const hybridarm::core::testing::SyntheticTelemetry gen;
  std::vector<TelemetrySample> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = gen.sample(from + i);
  return v;
}

/// The live plots at the size they have in a 1440 x 900 window, 30 s window full of 1 kHz data.
struct FullPanel {
  LivePlotPanel panel{
      hybridarm::ui::livePlotLimits(*hybridarm::core::defaultProfile().findJoint("J2"))};
  std::uint64_t next = 0;
  FullPanel() {
    panel.resize(1000, 660);
    panel.show();
    panel.setWindowSeconds(30.0);
    const auto v = synthetic(0, 30'000);
    panel.append(v);
    next = v.size();
    QApplication::processEvents();
  }
};

void BM_LivePlotFrameAllTraces(benchmark::State& state) {
  // Decimate, replot into QCustomPlot's buffer, and paint the widget (the blit to the window's
  // backing store), as one frame costs the GUI thread.
  FullPanel f;
  for (auto _ : state) {
    QElapsedTimer t;
    t.start();
    f.panel.renderFrame();
    f.panel.plot()->repaint();
    state.SetIterationTime(static_cast<double>(t.nsecsElapsed()) * 1e-9);
  }
  state.counters["points"] = f.panel.pointCount(hybridarm::ui::Trace::kAngle);
}
BENCHMARK(BM_LivePlotFrameAllTraces)->UseManualTime()->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_LivePlotReplotOnly(benchmark::State& state) {
  // The drawing part of a frame (QCustomPlot::replot of the decimated graphs), for the breakdown.
  FullPanel f;
  f.panel.renderFrame();
  for (auto _ : state) {
    QElapsedTimer t;
    t.start();
    f.panel.plot()->replot();
    state.SetIterationTime(static_cast<double>(t.nsecsElapsed()) * 1e-9);
  }
}
BENCHMARK(BM_LivePlotReplotOnly)->UseManualTime()->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_LivePlotFrameSteadyState(benchmark::State& state) {
  // A frame as the application draws it at 40 Hz: 25 new samples appended, then decimate + replot.
  FullPanel f;
  for (auto _ : state) {
    const auto v = synthetic(f.next, 25);
    f.next += 25;
    QElapsedTimer t;
    t.start();
    f.panel.append(v);
    f.panel.renderFrame();
    state.SetIterationTime(static_cast<double>(t.nsecsElapsed()) * 1e-9);
  }
}
BENCHMARK(BM_LivePlotFrameSteadyState)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);

void BM_LaunchToReadyWindow(benchmark::State& state) {
  // Building every object of the application (database opened or created, panels, first
  // reproduction of the paper's figures) and showing the window until it has been painted.
  QTemporaryDir dir;
  for (auto _ : state) {
    QElapsedTimer t;
    t.start();
    auto gui = std::make_unique<hybridarm::app::GuiApp>(
        hybridarm::ui::ProfileChoice{hybridarm::core::defaultProfile(), QStringLiteral("built-in"),
                                     "{}"},
        dir.filePath(QStringLiteral("b.sqlite")).toStdString());
    gui->window().resize(1440, 900);
    gui->window().show();
    QApplication::processEvents();
    gui->window().repaint();
    state.SetIterationTime(static_cast<double>(t.nsecsElapsed()) * 1e-9);
    gui.reset();
  }
}
BENCHMARK(BM_LaunchToReadyWindow)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(5);

void BM_GuiThreadCpuWithTelemetry(benchmark::State& state) {
  // A real session on the simulated exoskeleton at 1 kHz for 10 s of wall time: the GUI thread
  // drains, records events, plots at 40 Hz and updates the status bar. Reported: its CPU time as
  // a share of one core, and the frames per second the plots reached.
  QTemporaryDir dir;
  auto gui = std::make_unique<hybridarm::app::GuiApp>(
      hybridarm::ui::ProfileChoice{hybridarm::core::defaultProfile(), QStringLiteral("built-in"),
                                   "{}"},
      dir.filePath(QStringLiteral("c.sqlite")).toStdString());
  gui->window().resize(1440, 900);
  gui->window().show();
  QApplication::processEvents();
  if (auto why = gui->startDemoSession(QStringLiteral("BENCH"), QStringLiteral("bench"))) {
    state.SkipWithError(qPrintable(*why));
    return;
  }
  double cpu = 0.0;
  double wall = 0.0;
  for (auto _ : state) {
    const double c0 = threadCpuSeconds();
    QElapsedTimer t;
    t.start();
    QEventLoop loop;
    QTimer::singleShot(10'000, &loop, &QEventLoop::quit);
    loop.exec();
    cpu = threadCpuSeconds() - c0;
    wall = static_cast<double>(t.nsecsElapsed()) * 1e-9;
    state.SetIterationTime(wall);
  }
  auto* live = gui->window().therapyPage()->livePlot();
  state.counters["gui_cpu_percent"] = 100.0 * cpu / wall;
  state.counters["plot_fps"] = live->framesPerSecond();
  state.counters["samples"] = static_cast<double>(live->buffer().appended());
  gui.reset();
}
BENCHMARK(BM_GuiThreadCpuWithTelemetry)->UseManualTime()->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  QStandardPaths::setTestModeEnabled(true);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
