#pragma once
/// The always-visible controls: Start (Resume after a reset), Stop, the large Emergency stop
/// (Space / Esc), the fault banner with its plain-language message and the explicit Reset, and a
/// line for the latest notice (a refusal in red). The e-stop button acts on press, not release.
/// GUI thread only.

#include <QWidget>

#include "core/safety/fault_code.h"
#include "ui/session_controller.h"

class QFrame;
class QLabel;
class QPushButton;

namespace hybridarm::ui {

class TherapyControls : public QWidget {
  Q_OBJECT

 public:
  explicit TherapyControls(QWidget* parent = nullptr);

  void setPhase(SessionPhase phase);
  void showFault(core::FaultCode fault, const QString& message);
  void clearFault();
  void showNotice(const QString& text, bool error);

  [[nodiscard]] QPushButton* startButton() const noexcept { return start_; }
  [[nodiscard]] QPushButton* stopButton() const noexcept { return stop_; }
  [[nodiscard]] QPushButton* emergencyButton() const noexcept { return estop_; }
  [[nodiscard]] QPushButton* resetButton() const noexcept { return reset_; }
  [[nodiscard]] QFrame* faultBanner() const noexcept { return banner_; }
  [[nodiscard]] QString faultText() const;
  [[nodiscard]] QString noticeText() const;

 signals:
  void startClicked();
  void resumeClicked();
  void stopClicked();
  void emergencyStopPressed();
  void resetClicked();

 private:
  void styleButtons();
  void buildFaultBanner();

  QPushButton* start_;
  QPushButton* stop_;
  QPushButton* estop_;
  QFrame* banner_;
  QLabel* fault_title_;
  QLabel* fault_text_;
  QPushButton* reset_;
  QLabel* phase_;
  QLabel* notice_;
  SessionPhase phase_value_ = SessionPhase::kIdle;
};

/// The phase in the therapist's words ("Running", "Stopped by a fault", ...), translated.
[[nodiscard]] QString phaseText(SessionPhase phase);

}  // namespace hybridarm::ui
