#include "ui/session_status_bar.h"

#include <QLabel>
#include <QLocale>

#include "core/safety/supervisor_status.h"
#include "ui/therapy_controls.h"

namespace hybridarm::ui {
namespace {

QLabel* field(QStatusBar* bar, int stretch) {
  auto* l = new QLabel(bar);
  l->setTextInteractionFlags(Qt::TextSelectableByMouse);
  l->setContentsMargins(6, 0, 6, 0);
  bar->addPermanentWidget(l, stretch);
  return l;
}

QString microseconds(std::int64_t ns) {
  return QLocale().toString(static_cast<double>(ns) / 1000.0, 'f', 0);
}

}  // namespace

SessionStatusBar::SessionStatusBar(QWidget* parent)
    : QStatusBar(parent),
      device_(field(this, 0)),
      rate_(field(this, 0)),
      loop_(field(this, 0)),
      supervisor_(field(this, 0)),
      recording_(field(this, 0)),
      database_(field(this, 1)) {
  database_->setTextFormat(Qt::PlainText);
  database_->setMinimumWidth(120);
  showStatus({});
}

void SessionStatusBar::showStatus(const SessionStatus& s) {
  const bool open = !s.device.isEmpty();
  if (open) {
    device_->setText(tr("Device: %1 — %2").arg(s.device, phaseText(s.phase)));
  } else {
    device_->setText(tr("Device: not connected"));
  }
  showLoop(s, open);
  if (open && s.facade.have_sample) {
    supervisor_->setText(
        tr("Supervisor: %1")
            .arg(QString::fromUtf8(core::stateName(s.facade.supervisor_state).data())));
    supervisor_->setStyleSheet(s.facade.supervisor_state == core::SupervisorState::kFault
                                   ? QStringLiteral("color: #d1453b; font-weight: bold;")
                                   : QString());
  } else {
    supervisor_->setText(tr("Supervisor: —"));
    supervisor_->setStyleSheet({});
  }
  showRecording(s);
  database_->setText(s.database_ok ? tr("Database: %1").arg(s.database)
                                   : tr("Database unavailable: %1").arg(s.database));
  database_->setToolTip(s.database);
  database_->setStyleSheet(s.database_ok ? QString() : QStringLiteral("color: #d1453b;"));
}

void SessionStatusBar::showLoop(const SessionStatus& s, bool open) {
  const auto& loop = s.facade.loop;
  if (!open || !s.facade.loop_running) {
    rate_->setText(tr("loop stopped"));
    rate_->setToolTip({});
    loop_->clear();
    return;
  }
  rate_->setText(
      tr("%1 Hz · p99 latency %2 µs")
          .arg(QLocale().toString(s.rate_hz, 'f', 0), microseconds(loop.wake_latency.p99_ns)));
  rate_->setToolTip(tr("Control cycles per second; wake-up latency p50 %1 µs, p99 %2 µs, max %3 µs")
                        .arg(microseconds(loop.wake_latency.p50_ns),
                             microseconds(loop.wake_latency.p99_ns),
                             microseconds(loop.wake_latency.max_ns)));
  loop_->setText(
      tr("overruns %1 · %2")
          .arg(loop.overruns)
          .arg(loop.rt_priority_granted ? tr("real-time priority") : tr("no real-time priority")));
  loop_->setToolTip(QString::fromStdString(loop.rt_priority_report.message));
  loop_->setStyleSheet(loop.overruns > 0 ? QStringLiteral("color: #d1453b;") : QString());
}

void SessionStatusBar::showRecording(const SessionStatus& s) {
  if (!s.recorder) {
    recording_->setText(tr("Recording: off"));
    recording_->setStyleSheet({});
    recording_->setToolTip(tr("A session is recorded from Start to Stop"));
    return;
  }
  const auto& r = *s.recorder;
  recording_->setText(tr("Recording: %1 written, %2 dropped")
                          .arg(QLocale().toString(static_cast<qulonglong>(r.samples_written)))
                          .arg(QLocale().toString(static_cast<qulonglong>(r.samples_dropped) +
                                                  static_cast<qulonglong>(r.samples_lost))));
  const bool bad =
      r.samples_dropped + r.samples_lost > 0 || r.incomplete || !s.record_error.isEmpty();
  recording_->setStyleSheet(bad ? QStringLiteral("color: #d1453b; font-weight: bold;") : QString());
  recording_->setToolTip(
      bad ? QString::fromStdString(r.incomplete_reason.empty() ? r.last_error
                                                               : r.incomplete_reason) +
                (s.record_error.isEmpty() ? QString() : QStringLiteral("\n") + s.record_error)
          : tr("Every sample is being written to the database"));
}

QString SessionStatusBar::deviceText() const { return device_->text(); }
QString SessionStatusBar::loopText() const {
  return rate_->text() + QStringLiteral(" · ") + loop_->text();
}
QString SessionStatusBar::supervisorText() const { return supervisor_->text(); }
QString SessionStatusBar::recordingText() const { return recording_->text(); }
QString SessionStatusBar::databaseText() const { return database_->text(); }

}  // namespace hybridarm::ui
