#include "tests/ui/session_driver.h"

#include <QElapsedTimer>
#include <QPushButton>
#include <QSignalSpy>
#include <QtTest>

#include <algorithm>

#include "ui/live_plot_panel.h"
#include "ui/therapy_controls.h"
#include "ui/therapy_page.h"

namespace hybridarm::ui::testing {

bool SessionDriver::waitForPhase(SessionPhase phase, int timeout_ms) {
  QElapsedTimer t;
  t.start();
  SessionController& c = gui_.controller();
  QSignalSpy spy(&c, &SessionController::phaseChanged);
  while (c.phase() != phase && t.elapsed() < timeout_ms) spy.wait(50);
  return c.phase() == phase;
}

bool SessionDriver::driveToRunning(int timeout_ms) {
  QElapsedTimer t;
  t.start();
  SessionController& c = gui_.controller();
  TherapyControls* controls = gui_.window().therapyControls();
  QSignalSpy spy(&c, &SessionController::phaseChanged);
  while (t.elapsed() < timeout_ms) {
    switch (c.phase()) {
      case SessionPhase::kRunning:
        return true;
      case SessionPhase::kFault:
        qWarning("the supervisor latched %s while the test waited to drive: resetting",
                 core::technicalName(c.fault()).data());
        ++spontaneous_faults_;
        QTest::mouseClick(controls->resetButton(), Qt::LeftButton);
        spy.wait(100);
        break;
      case SessionPhase::kPaused:
        QTest::mouseClick(controls->startButton(), Qt::LeftButton);
        break;
      default:
        spy.wait(50);
        break;
    }
  }
  return c.phase() == SessionPhase::kRunning;
}

bool SessionDriver::runFor(double seconds, int timeout_ms) {
  QElapsedTimer t;
  t.start();
  const LiveTraceBuffer& buffer = gui_.window().therapyPage()->livePlot()->buffer();
  QSignalSpy spy(&gui_.adapter(), &FacadeAdapter::statusUpdated);
  double since = -1.0;
  while (t.elapsed() < timeout_ms) {
    if (gui_.controller().phase() != SessionPhase::kRunning) {
      since = -1.0;
      if (!driveToRunning(std::max(1, timeout_ms - static_cast<int>(t.elapsed())))) return false;
    }
    if (since < 0.0) since = buffer.newestTime();
    if (buffer.newestTime() >= since + seconds) return true;
    spy.wait(100);
  }
  return false;
}

bool SessionDriver::resetToPaused() {
  QTest::mouseClick(gui_.window().therapyControls()->resetButton(), Qt::LeftButton);
  return waitForPhase(SessionPhase::kPaused);
}

}  // namespace hybridarm::ui::testing
