#pragma once
/// Space and Esc as the application-wide emergency stop. Installed on the QApplication, it sees
/// every key event of every window and dialog before any widget (so a focused field or button
/// cannot swallow the key) and, while a session is open, triggers the stop on the key press and
/// consumes the key. With no session open the keys pass through (nothing moves; a name may need
/// its space). The trigger is FacadeAdapter::emergencyStop()'s one atomic store, made inside the
/// key event: no queued signal, timer or lock stands between the key and the loop's flag.
/// GUI thread.

#include <QObject>

#include <functional>

namespace hybridarm::ui {

class EmergencyStopFilter : public QObject {
  Q_OBJECT

 public:
  /// `trigger` stops; `armed` says whether a session is open.
  EmergencyStopFilter(std::function<void()> trigger, std::function<bool()> armed,
                      QObject* parent = nullptr);

  /// Key presses that triggered the stop since construction.
  [[nodiscard]] int triggered() const noexcept { return triggered_; }

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  std::function<void()> trigger_;
  std::function<bool()> armed_;
  int triggered_ = 0;
};

}  // namespace hybridarm::ui
