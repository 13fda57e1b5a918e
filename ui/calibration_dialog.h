#pragma once
/// Session ▸ Calibrate arm…: the range the device may move the patient's relaxed arm through to
/// weigh it (#20, core/session/arm_calibration.h), within the joint's free range and at least the
/// identification's 20°. Degrees at this edge only. GUI thread only.

#include <QDialog>

#include "core/profile/device_profile.h"
#include "core/session/arm_calibration.h"

class QDoubleSpinBox;
class QLabel;
class QPushButton;

namespace hybridarm::ui {

class CalibrationDialog : public QDialog {
  Q_OBJECT

 public:
  explicit CalibrationDialog(const core::DeviceProfile& profile, QWidget* parent = nullptr);

  /// The range the fields say [rad].
  [[nodiscard]] core::CalibrationRange range() const;
  /// Why the range cannot be used ("" when it can): core::calibrationMotion()'s words.
  [[nodiscard]] QString problem() const;

  [[nodiscard]] QDoubleSpinBox* lowerBox() const noexcept { return lower_deg_; }
  [[nodiscard]] QDoubleSpinBox* upperBox() const noexcept { return upper_deg_; }

 private:
  void revalidate();

  core::SafetyLimits limits_;
  QDoubleSpinBox* lower_deg_;
  QDoubleSpinBox* upper_deg_;
  QLabel* problem_;
  QPushButton* ok_ = nullptr;
};

}  // namespace hybridarm::ui
