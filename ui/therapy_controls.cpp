#include "ui/therapy_controls.h"

#include <QCoreApplication>
#include <QFrame>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QVBoxLayout>

#include "core/safety/fault_code.h"

namespace hybridarm::ui {

QString phaseText(SessionPhase phase) {
  const auto t = [](const char* s) { return QCoreApplication::translate("TherapyControls", s); };
  switch (phase) {
    case SessionPhase::kIdle:
      return t("No session");
    case SessionPhase::kStarting:
      return t("Starting…");
    case SessionPhase::kRunning:
      return t("Running");
    case SessionPhase::kPaused:
      return t("Paused: press Resume or Stop");
    case SessionPhase::kYielded:
      return t("Gave way to the patient: press Resume or Stop");
    case SessionPhase::kFault:
      return t("Stopped by a fault");
    case SessionPhase::kStopping:
      return t("Stopping…");
  }
  return {};
}

TherapyControls::TherapyControls(QWidget* parent)
    : QWidget(parent),
      start_(new QPushButton(tr("Start"), this)),
      stop_(new QPushButton(tr("Stop"), this)),
      estop_(new QPushButton(this)),
      banner_(new QFrame(this)),
      fault_title_(new QLabel(banner_)),
      fault_text_(new QLabel(banner_)),
      reset_(new QPushButton(tr("Reset fault"), banner_)),
      phase_(new QLabel(this)),
      notice_(new QLabel(this)) {
  styleButtons();
  buildFaultBanner();
  QFont phase_font = phase_->font();
  phase_font.setBold(true);
  phase_->setFont(phase_font);
  notice_->setWordWrap(true);
  notice_->setTextInteractionFlags(Qt::TextSelectableByMouse);

  start_->setMaximumWidth(170);
  stop_->setMaximumWidth(170);
  auto* status = new QVBoxLayout;
  status->addWidget(phase_);
  status->addWidget(notice_);
  status->addStretch();
  auto* top = new QHBoxLayout;
  top->addWidget(start_, 0, Qt::AlignVCenter);
  top->addWidget(stop_, 0, Qt::AlignVCenter);
  top->addSpacing(12);
  top->addLayout(status, 1);
  top->addWidget(estop_, 0, Qt::AlignVCenter);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addLayout(top);
  layout->addWidget(banner_);

  connect(start_, &QPushButton::clicked, this, [this] {
    if (phase_value_ == SessionPhase::kPaused || phase_value_ == SessionPhase::kYielded) {
      Q_EMIT resumeClicked();
    } else {
      Q_EMIT startClicked();
    }
  });
  connect(stop_, &QPushButton::clicked, this, &TherapyControls::stopClicked);
  connect(estop_, &QPushButton::pressed, this, &TherapyControls::emergencyStopPressed);
  connect(reset_, &QPushButton::clicked, this, &TherapyControls::resetClicked);
  setPhase(SessionPhase::kIdle);
}

void TherapyControls::styleButtons() {
  for (QPushButton* b : {start_, stop_}) {
    b->setMinimumHeight(44);
    b->setMinimumWidth(110);
    QFont f = b->font();
    f.setPointSizeF(f.pointSizeF() * 1.15);
    f.setBold(true);
    b->setFont(f);
  }
  start_->setToolTip(tr("Start a recorded session (F5)"));
  stop_->setToolTip(
      tr("End the session: the motor ramps down, then the recording closes (Shift+F5)"));

  estop_->setObjectName(QStringLiteral("emergencyStop"));
  estop_->setText(tr("EMERGENCY STOP\nSpace / Esc"));
  estop_->setToolTip(
      tr("Stops the exoskeleton at once. Space or Esc anywhere in the application does the same."));
  estop_->setMinimumSize(220, 88);
  estop_->setFocusPolicy(Qt::NoFocus);
  estop_->setStyleSheet(
      QStringLiteral("QPushButton#emergencyStop { background: #c62828; color: white; font-weight: "
                     "bold; font-size: 17px;"
                     " border: 3px solid #7f0000; border-radius: 10px; padding: 6px 14px; }"
                     "QPushButton#emergencyStop:hover { background: #d32f2f; }"
                     "QPushButton#emergencyStop:pressed { background: #8e0000; }"));
}

void TherapyControls::buildFaultBanner() {
  banner_->setObjectName(QStringLiteral("faultBanner"));
  banner_->setStyleSheet(QStringLiteral(
      "QFrame#faultBanner { background: #fff4e5; border: 2px solid #e65100; border-radius: 8px; }"
      "QFrame#faultBanner QLabel { color: #3e2100; background: transparent; }"));
  QFont title_font = fault_title_->font();
  title_font.setBold(true);
  title_font.setPointSizeF(title_font.pointSizeF() * 1.1);
  fault_title_->setFont(title_font);
  fault_text_->setWordWrap(true);
  fault_text_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  reset_->setMinimumHeight(36);
  reset_->setToolTip(tr("Acknowledge the fault once its cause is dealt with; then Resume or Stop"));
  auto* banner_layout = new QHBoxLayout(banner_);
  auto* banner_text = new QVBoxLayout;
  banner_text->addWidget(fault_title_);
  banner_text->addWidget(fault_text_);
  banner_layout->addLayout(banner_text, 1);
  banner_layout->addWidget(reset_, 0, Qt::AlignVCenter);
  banner_->hide();
}

void TherapyControls::setPhase(SessionPhase phase) {
  phase_value_ = phase;
  const bool open = phase != SessionPhase::kIdle;
  const bool resumable = phase == SessionPhase::kPaused || phase == SessionPhase::kYielded;
  start_->setText(resumable ? tr("Resume") : tr("Start"));
  start_->setEnabled(phase == SessionPhase::kIdle || resumable);
  stop_->setEnabled(open && phase != SessionPhase::kStopping);
  phase_->setText(phaseText(phase));
  if (phase != SessionPhase::kFault) banner_->hide();
}

void TherapyControls::showFault(core::FaultCode fault, const QString& message) {
  fault_title_->setText(fault == core::FaultCode::kEmergencyStop
                            ? tr("Emergency stop")
                            : tr("The exoskeleton stopped itself"));
  fault_text_->setText(message);
  banner_->show();
}

void TherapyControls::clearFault() { banner_->hide(); }

void TherapyControls::showNotice(const QString& text, bool error) {
  notice_->setText(text);
  notice_->setStyleSheet(error ? QStringLiteral("color: #d1453b;") : QString());
}

QString TherapyControls::faultText() const {
  return banner_->isHidden() ? QString() : fault_text_->text();
}

QString TherapyControls::noticeText() const { return notice_->text(); }

}  // namespace hybridarm::ui
