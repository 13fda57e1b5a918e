#pragma once
/// Drives a therapy session of the real GUI wiring (app::GuiApp) the way a therapist's clicks do,
/// waiting on signals with deadlines, never sleeping. A fault the loaded test machine may cause
/// (cycle timing: the supervisor doing its job) is reset, counted and reported with a warning.
/// GUI thread only.

#include "app/gui/gui_app.h"

namespace hybridarm::ui::testing {

class SessionDriver {
 public:
  explicit SessionDriver(app::GuiApp& gui) : gui_(gui) {}

  /// True once the controller is in `phase`, false after the deadline.
  bool waitForPhase(SessionPhase phase, int timeout_ms = 10000);
  /// Brings the therapy to Running (Start or Resume; Reset first after a spontaneous fault).
  bool driveToRunning(int timeout_ms = 20000);
  /// Keeps the therapy running until `seconds` of telemetry arrived in a row.
  bool runFor(double seconds, int timeout_ms = 60000);
  /// Reset fault, then true once the therapy is paused.
  bool resetToPaused();
  [[nodiscard]] int spontaneousFaults() const noexcept { return spontaneous_faults_; }

 private:
  app::GuiApp& gui_;
  int spontaneous_faults_ = 0;
};

}  // namespace hybridarm::ui::testing
