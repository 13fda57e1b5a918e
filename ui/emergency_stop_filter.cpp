#include "ui/emergency_stop_filter.h"

#include <QEvent>
#include <QKeyEvent>

namespace hybridarm::ui {
namespace {

bool isStopKey(const QKeyEvent& e) {
  const int key = e.key();
  if (key != Qt::Key_Space && key != Qt::Key_Escape) return false;
  // Keypad and Shift still stop (a hurried hand); Ctrl/Alt/Meta combinations are other commands.
  const auto mods = e.modifiers() & ~(Qt::KeypadModifier | Qt::ShiftModifier);
  return mods == Qt::NoModifier;
}

}  // namespace

EmergencyStopFilter::EmergencyStopFilter(std::function<void()> trigger, std::function<bool()> armed,
                                         QObject* parent)
    : QObject(parent), trigger_(std::move(trigger)), armed_(std::move(armed)) {}

bool EmergencyStopFilter::eventFilter(QObject* watched, QEvent* event) {
  const QEvent::Type type = event->type();
  if (type != QEvent::KeyPress && type != QEvent::ShortcutOverride && type != QEvent::KeyRelease) {
    return QObject::eventFilter(watched, event);
  }
  const auto* key = static_cast<QKeyEvent*>(event);
  if (!isStopKey(*key) || !armed_()) return QObject::eventFilter(watched, event);
  if (type == QEvent::ShortcutOverride) {
    // Claim the key so no shortcut (a dialog's Esc, a button's Space) acts on it; the key press
    // that follows comes back here.
    event->accept();
    return true;
  }
  if (type == QEvent::KeyPress) {
    trigger_();
    ++triggered_;
  }
  return true;
}

}  // namespace hybridarm::ui
