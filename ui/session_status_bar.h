#pragma once
/// The status bar: device state, control rate and latency p99, overruns and whether the loop has
/// real-time priority, the supervisor's state, the recording (samples written and dropped) and
/// the database's path. Each is a permanent label whose tooltip gives the detail.
/// GUI thread only.

#include <QStatusBar>

#include "ui/session_controller.h"

class QLabel;

namespace hybridarm::ui {

class SessionStatusBar : public QStatusBar {
  Q_OBJECT

 public:
  explicit SessionStatusBar(QWidget* parent = nullptr);

  void showStatus(const SessionStatus& status);

  [[nodiscard]] QString deviceText() const;
  [[nodiscard]] QString loopText() const;
  [[nodiscard]] QString supervisorText() const;
  [[nodiscard]] QString recordingText() const;
  [[nodiscard]] QString databaseText() const;

 private:
  void showLoop(const SessionStatus& s, bool open);
  void showRecording(const SessionStatus& s);
  QLabel* device_;
  QLabel* rate_;
  QLabel* loop_;
  QLabel* supervisor_;
  QLabel* recording_;
  QLabel* database_;
};

}  // namespace hybridarm::ui
