#include "ui/calibration_dialog.h"

#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QPushButton>
#include <QVBoxLayout>

#include <stdexcept>

#include "core/model/units.h"
#include "core/session/device_safety_rules.h"
#include "ui/dialog_fields.h"

namespace hybridarm::ui {
namespace {

QDoubleSpinBox* angleBox(const core::RangeLimits& free_range) {
  return numberField(core::radToDeg(free_range.soft_min_rad),
                     core::radToDeg(free_range.soft_max_rad), 1, 5.0, QStringLiteral(" °"));
}

}  // namespace

CalibrationDialog::CalibrationDialog(const core::DeviceProfile& profile, QWidget* parent)
    : QDialog(parent),
      limits_(core::sessionSafetyLimits(profile, core::DeviceKind::kSimulated, {})),
      lower_deg_(angleBox(limits_.range)),
      upper_deg_(angleBox(limits_.range)),
      problem_(new QLabel) {
  setWindowTitle(tr("Calibrate the arm"));
  auto* intro = new QLabel(
      tr("The device moves the patient's arm slowly back and forth through this range, with the "
         "supervisor and the interaction reflex watching, then weighs the arm and the joint's "
         "friction from the recorded motion. Ask the patient to relax and not to help. A good fit "
         "is stored for the patient and used in their sessions."));
  intro->setWordWrap(true);
  problem_->setWordWrap(true);
  problem_->setStyleSheet(QStringLiteral("color: #b00020"));
  auto* form = new QFormLayout;
  form->addRow(tr("From"), lower_deg_);
  form->addRow(tr("To"), upper_deg_);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  ok_ = buttons->button(QDialogButtonBox::Ok);
  ok_->setText(tr("Start the calibration"));
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(intro);
  layout->addLayout(form);
  layout->addWidget(problem_);
  layout->addWidget(buttons);
  const core::CalibrationRange d = core::defaultCalibrationRange();
  lower_deg_->setValue(core::radToDeg(d.q_low_rad));
  upper_deg_->setValue(core::radToDeg(d.q_high_rad));
  for (QDoubleSpinBox* box : {lower_deg_, upper_deg_})
    connect(box, &QDoubleSpinBox::valueChanged, this, &CalibrationDialog::revalidate);
  revalidate();
}

core::CalibrationRange CalibrationDialog::range() const {
  return {core::degToRad(lower_deg_->value()), core::degToRad(upper_deg_->value())};
}

QString CalibrationDialog::problem() const {
  try {
    (void)core::calibrationMotion(range(), limits_);
  } catch (const std::invalid_argument& e) {
    return QString::fromStdString(e.what());
  }
  return {};
}

void CalibrationDialog::revalidate() {
  const QString why = problem();
  problem_->setText(why);
  problem_->setVisible(!why.isEmpty());
  ok_->setEnabled(why.isEmpty());
}

}  // namespace hybridarm::ui
