#pragma once
/// The therapy's settings for the selected mode: stiffness Kd and damping Bd (with the range that
/// applies), the resistive load (assist / resist), the trajectory (centre q0, amplitude, a fixed
/// frequency with repetitions or a duration, or a rising-frequency sweep) and the pneumatic muscles
/// (the slow part of the torque, "Balance gravity at q0" with the pressures it computes, or fixed
/// pressures pa and pb). Only the settings the mode uses are shown. Every edit is checked by the
/// controller's own rule (the checker): a refused value keeps Apply disabled and its field shows
/// the sentence why. Each mode keeps its own settings while another is selected.
/// Units on the fields: deg, Hz, s, N m/rad, N m s/rad, N m, kPa; the config holds SI (rad, rad/s).
/// GUI thread only.

#include <QWidget>

#include <array>
#include <functional>
#include <optional>

#include "core/control/controller_config.h"
#include "core/profile/device_profile.h"

class QCheckBox;
class QComboBox;
class QGroupBox;
class QLabel;
class QPushButton;
class QSpinBox;

class QFormLayout;
class QHBoxLayout;

namespace hybridarm::ui {

class FieldRow;

class ParametersPanel : public QWidget {
  Q_OBJECT

 public:
  using Checker = std::function<std::optional<QString>(const core::ControllerConfig&)>;

  ParametersPanel(const core::JointProfile& joint, double gravity_m_s2, QWidget* parent = nullptr);

  /// The controller's rule for refusing settings (SessionController::check).
  void setChecker(Checker checker);
  void setJoint(const core::JointProfile& joint, double gravity_m_s2);
  /// Whether the exoskeleton carries an arm (the load "Balance gravity at q0" balances).
  void setArmLoad(bool arm);

  /// Shows the mode's settings (each mode keeps its own).
  void setMode(core::ControlMode mode);
  [[nodiscard]] core::ControlMode mode() const noexcept { return mode_; }
  /// The settings as the fields hold them.
  [[nodiscard]] core::ControllerConfig config() const;
  /// What is in force: the fields load it for its mode, and Apply shows whether edits differ.
  void setApplied(const core::ControllerConfig& applied);
  [[nodiscard]] bool pending() const;
  /// The refusal of the current settings, "" when they can be applied.
  [[nodiscard]] QString refusal() const noexcept { return refusal_; }
  /// Apply, as its button does (if enabled).
  void requestApply();

  // Fields, for tests and tab order.
  [[nodiscard]] FieldRow* stiffnessField() const noexcept { return kd_; }
  [[nodiscard]] FieldRow* dampingField() const noexcept { return bd_; }
  [[nodiscard]] FieldRow* supportField() const noexcept { return support_; }
  [[nodiscard]] QCheckBox* frictionObserverBox() const noexcept { return observer_; }
  [[nodiscard]] FieldRow* centreField() const noexcept { return q0_; }
  [[nodiscard]] FieldRow* amplitudeField() const noexcept { return amplitude_; }
  [[nodiscard]] FieldRow* frequencyField() const noexcept { return frequency_; }
  [[nodiscard]] FieldRow* paField() const noexcept { return pa_; }
  [[nodiscard]] FieldRow* pbField() const noexcept { return pb_; }
  [[nodiscard]] QComboBox* pneumaticBox() const noexcept { return pneumatic_box_; }
  [[nodiscard]] QLabel* balanceLabel() const noexcept { return balance_label_; }
  [[nodiscard]] QPushButton* applyButton() const noexcept { return apply_; }

 signals:
  void applyRequested(const hybridarm::core::ControllerConfig& config);

 private:
  void build();
  void buildImpedanceFields(QFormLayout& impedance, QFormLayout& resist);
  void buildTrajectoryFields(QFormLayout& form);
  void buildPneumaticFields(QFormLayout& form);
  QHBoxLayout* buildButtons();
  void connectFields();
  void loadFields(const core::ControllerConfig& c);
  void storeFields();
  void updateVisibility();
  void updateRanges();
  void revalidate();
  [[nodiscard]] FieldRow* fieldFor(const QString& sentence) const;
  [[nodiscard]] QString balanceText(const core::ControllerConfig& c) const;

  core::JointProfile joint_;
  double gravity_m_s2_;
  bool arm_load_ = false;
  Checker checker_;
  core::ControlMode mode_ = core::ControlMode::kPatientInCharge;
  std::array<core::ControllerConfig, 3> configs_;
  core::ControllerConfig applied_;
  QString refusal_;
  bool loading_ = false;

  QGroupBox* impedance_ = nullptr;
  QGroupBox* resist_ = nullptr;
  QGroupBox* trajectory_ = nullptr;
  QGroupBox* pneumatics_ = nullptr;
  FieldRow* kd_ = nullptr;
  FieldRow* support_ = nullptr;
  QCheckBox* observer_ = nullptr;
  FieldRow* bd_ = nullptr;
  FieldRow* viscous_ = nullptr;
  FieldRow* constant_ = nullptr;
  QComboBox* motion_box_ = nullptr;
  FieldRow* q0_ = nullptr;
  FieldRow* amplitude_ = nullptr;
  FieldRow* frequency_ = nullptr;
  FieldRow* final_frequency_ = nullptr;
  QComboBox* length_box_ = nullptr;
  QSpinBox* repetitions_ = nullptr;
  FieldRow* duration_ = nullptr;
  QComboBox* pneumatic_box_ = nullptr;
  FieldRow* cocontraction_ = nullptr;
  FieldRow* balance_q0_ = nullptr;
  QLabel* balance_label_ = nullptr;
  FieldRow* pa_ = nullptr;
  FieldRow* pb_ = nullptr;
  QLabel* state_ = nullptr;
  QPushButton* apply_ = nullptr;
  QPushButton* revert_ = nullptr;
};

}  // namespace hybridarm::ui
