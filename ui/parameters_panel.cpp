#include "ui/parameters_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QShortcut>
#include <QSpinBox>
#include <QVBoxLayout>

#include <cmath>
#include <numbers>

#include "core/control/controller_config_json.h"
#include "core/control/pressure_allocation.h"
#include "core/control/trajectory.h"
#include "core/model/units.h"
#include "ui/controller_defaults.h"
#include "ui/field_row.h"

namespace hybridarm::ui {
namespace {

using core::degToRad;
using core::radToDeg;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

int modeIndex(core::ControlMode m) { return static_cast<int>(m); }

}  // namespace

ParametersPanel::ParametersPanel(const core::JointProfile& joint, double gravity_m_s2,
                                 QWidget* parent)
    : QWidget(parent), joint_(joint), gravity_m_s2_(gravity_m_s2) {
  for (int m = 0; m < 3; ++m)
    configs_[static_cast<std::size_t>(m)] = defaultConfigFor(static_cast<core::ControlMode>(m));
  applied_ = configs_[0];
  checker_ = [this](const core::ControllerConfig& c) -> std::optional<QString> {
    if (auto why = core::checkControllerConfig(c, joint_)) return QString::fromStdString(*why);
    return std::nullopt;
  };
  build();
  updateRanges();
  loadFields(configs_[0]);
  updateVisibility();
  revalidate();
}

void ParametersPanel::build() {
  const auto group = [this](const QString& title, QFormLayout*& form) {
    auto* box = new QGroupBox(title, this);
    form = new QFormLayout(box);
    form->setFieldGrowthPolicy(QFormLayout::ExpandingFieldsGrow);
    return box;
  };
  QFormLayout* f_imp = nullptr;
  QFormLayout* f_res = nullptr;
  QFormLayout* f_tra = nullptr;
  QFormLayout* f_pne = nullptr;
  impedance_ = group(tr("Impedance"), f_imp);
  resist_ = group(tr("Resistive load"), f_res);
  trajectory_ = group(tr("Trajectory"), f_tra);
  pneumatics_ = group(tr("Pneumatic muscles"), f_pne);
  buildImpedanceFields(*f_imp, *f_res);
  buildTrajectoryFields(*f_tra);
  buildPneumaticFields(*f_pne);

  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  for (QGroupBox* box : {impedance_, resist_, trajectory_, pneumatics_}) layout->addWidget(box);
  layout->addLayout(buildButtons());
  layout->addStretch();
  connectFields();
}

void ParametersPanel::buildImpedanceFields(QFormLayout& impedance, QFormLayout& resist) {
  // The profile's ratings bound these (updateRanges()); the spin boxes never offer more.
  kd_ = new FieldRow(0.0, joint_.ratings.stiffness_max_nm_per_rad, 1, 5.0, tr("N·m/rad"), this);
  bd_ = new FieldRow(0.0, joint_.ratings.damping_max_nms_per_rad, 2, 0.5, tr("N·m·s/rad"), this);
  impedance.addRow(tr("Stiffness Kd"), kd_);
  impedance.addRow(tr("Damping Bd"), bd_);
  // Percent at this edge; a share 0..1 inside (ControllerConfig::arm_support, #20).
  support_ = new FieldRow(0.0, 100.0, 0, 10.0, tr("%"), this);
  support_->setToolTip(
      tr("The share of the arm's weight the device carries (the patient's "
         "calibration, if any); the patient carries the rest"));
  impedance.addRow(tr("Arm-weight support"), support_);
  // ControllerConfig::observe_friction (#20): where the patient leads, off by default.
  observer_ = new QCheckBox(tr("Velocity from the motor's encoder"), this);
  observer_->setToolTip(
      tr("Friction observer: the motor's finer encoder gives the velocity, so the joint's "
         "friction is compensated sooner when the patient starts or turns"));
  impedance.addRow(tr("Friction observer"), observer_);
  viscous_ = new FieldRow(0.0, 20.0, 2, 0.5, tr("N·m·s/rad"), this);
  constant_ = new FieldRow(0.0, 10.0, 2, 0.25, tr("N·m"), this);
  resist.addRow(tr("Viscous resistance"), viscous_);
  resist.addRow(tr("Constant resistance"), constant_);
}

void ParametersPanel::buildTrajectoryFields(QFormLayout& form) {
  motion_box_ = new QComboBox(this);
  motion_box_->addItem(tr("Harmonic (fixed frequency)"),
                       static_cast<int>(core::TrajectoryKind::kHarmonic));
  motion_box_->addItem(tr("Sweep (rising frequency)"),
                       static_cast<int>(core::TrajectoryKind::kSweep));
  q0_ = new FieldRow(0.0, 360.0, 1, 1.0, tr("deg"), this);
  amplitude_ = new FieldRow(0.0, 90.0, 1, 1.0, tr("deg"), this);
  const double f_max_hz = joint_.ratings.frequency_max_rad_s / kTwoPi;
  frequency_ = new FieldRow(0.01, f_max_hz, 2, 0.05, tr("Hz"), this);
  final_frequency_ = new FieldRow(0.01, f_max_hz, 2, 0.05, tr("Hz"), this);
  length_box_ = new QComboBox(this);
  length_box_->addItem(tr("Repetitions"));
  length_box_->addItem(tr("Duration"));
  repetitions_ = new QSpinBox(this);
  repetitions_->setRange(1, 1000);
  repetitions_->setSuffix(tr(" repetitions"));
  duration_ = new FieldRow(0.1, 3600.0, 1, 5.0, tr("s"), this);
  form.addRow(tr("Motion"), motion_box_);
  form.addRow(tr("Centre q0"), q0_);
  form.addRow(tr("Amplitude"), amplitude_);
  form.addRow(tr("Frequency"), frequency_);
  form.addRow(tr("Final frequency"), final_frequency_);
  form.addRow(tr("Length"), length_box_);
  form.addRow(QString(), repetitions_);
  form.addRow(tr("Duration"), duration_);
}

void ParametersPanel::buildPneumaticFields(QFormLayout& form) {
  pneumatic_box_ = new QComboBox(this);
  pneumatic_box_->addItem(tr("Take the slow part of the torque"),
                          static_cast<int>(core::PneumaticMode::kLowFrequency));
  pneumatic_box_->addItem(tr("Balance gravity at q0"),
                          static_cast<int>(core::PneumaticMode::kGravityBalance));
  pneumatic_box_->addItem(tr("Fixed pressures"), static_cast<int>(core::PneumaticMode::kFixed));
  cocontraction_ = new FieldRow(0.0, 600.0, 0, 5.0, tr("kPa"), this);
  balance_q0_ = new FieldRow(0.0, 360.0, 1, 1.0, tr("deg"), this);
  balance_label_ = new QLabel(this);
  pa_ = new FieldRow(0.0, 600.0, 0, 10.0, tr("kPa"), this);
  pb_ = new FieldRow(0.0, 600.0, 0, 10.0, tr("kPa"), this);
  form.addRow(tr("Muscles"), pneumatic_box_);
  form.addRow(tr("Co-contraction"), cocontraction_);
  form.addRow(tr("Balance at q0"), balance_q0_);
  form.addRow(QString(), balance_label_);
  form.addRow(tr("Bundle a, pa"), pa_);
  form.addRow(tr("Bundle b, pb"), pb_);
}

QHBoxLayout* ParametersPanel::buildButtons() {
  state_ = new QLabel(this);
  state_->setWordWrap(true);
  apply_ = new QPushButton(tr("Apply"), this);
  apply_->setToolTip(tr("Apply the settings (Ctrl+Return); while running they blend in smoothly"));
  apply_->setDefault(true);
  revert_ = new QPushButton(tr("Revert"), this);
  revert_->setToolTip(tr("Go back to the settings in force"));
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(state_, 1);
  buttons->addWidget(revert_);
  buttons->addWidget(apply_);
  return buttons;
}

void ParametersPanel::connectFields() {
  for (FieldRow* f : {kd_, bd_, support_, viscous_, constant_, q0_, amplitude_, frequency_,
                      final_frequency_, duration_, cocontraction_, balance_q0_, pa_, pb_}) {
    connect(f, &FieldRow::edited, this, &ParametersPanel::storeFields);
  }
  connect(repetitions_, &QSpinBox::valueChanged, this, &ParametersPanel::storeFields);
  connect(observer_, &QCheckBox::toggled, this, &ParametersPanel::storeFields);
  for (QComboBox* box : {motion_box_, length_box_, pneumatic_box_}) {
    connect(box, &QComboBox::currentIndexChanged, this, [this] {
      updateVisibility();
      storeFields();
    });
  }
  connect(apply_, &QPushButton::clicked, this, &ParametersPanel::requestApply);
  connect(revert_, &QPushButton::clicked, this, [this] {
    configs_[static_cast<std::size_t>(modeIndex(mode_))] =
        applied_.mode == mode_ ? applied_ : defaultConfigFor(mode_);
    loadFields(configs_[static_cast<std::size_t>(modeIndex(mode_))]);
    revalidate();
  });
  auto* shortcut = new QShortcut(QKeySequence(Qt::CTRL | Qt::Key_Return), this);
  shortcut->setContext(Qt::WindowShortcut);
  connect(shortcut, &QShortcut::activated, this, &ParametersPanel::requestApply);
}

void ParametersPanel::setChecker(Checker checker) {
  checker_ = std::move(checker);
  revalidate();
}

void ParametersPanel::setJoint(const core::JointProfile& joint, double gravity_m_s2) {
  joint_ = joint;
  gravity_m_s2_ = gravity_m_s2;
  updateRanges();
  updateVisibility();  // the Kd hint names the profile's rating
  loadFields(configs_[static_cast<std::size_t>(modeIndex(mode_))]);
  revalidate();
}

void ParametersPanel::setArmLoad(bool arm) {
  arm_load_ = arm;
  revalidate();
}

void ParametersPanel::updateRanges() {
  const auto& g = joint_.params.geometry;
  const double lo = radToDeg(g.range_min_rad);
  const double hi = radToDeg(g.range_max_rad);
  q0_->setRange(lo, hi);
  balance_q0_->setRange(lo, hi);
  amplitude_->setRange(0.0, 0.5 * (hi - lo));
  const auto& pn = joint_.params.pneumatics;
  pa_->setRange(0.0, pn.bundle_a.max_pressure_kpa);
  pb_->setRange(0.0, pn.bundle_b.max_pressure_kpa);
  cocontraction_->setRange(0.0,
                           std::min(pn.bundle_a.max_pressure_kpa, pn.bundle_b.max_pressure_kpa));
  const core::ControllerRatings& rated = joint_.ratings;
  kd_->setRange(0.0, rated.stiffness_max_nm_per_rad);
  bd_->setRange(0.0, rated.damping_max_nms_per_rad);
  frequency_->setRange(0.01, rated.frequency_max_rad_s / kTwoPi);
  final_frequency_->setRange(0.01, rated.frequency_max_rad_s / kTwoPi);
}

void ParametersPanel::setMode(core::ControlMode mode) {
  if (mode == mode_) return;
  mode_ = mode;
  loadFields(configs_[static_cast<std::size_t>(modeIndex(mode))]);
  updateVisibility();
  revalidate();
}

void ParametersPanel::setApplied(const core::ControllerConfig& applied) {
  applied_ = applied;
  configs_[static_cast<std::size_t>(modeIndex(applied.mode))] = applied;
  if (applied.mode == mode_) loadFields(applied);
  revalidate();
}

void ParametersPanel::loadFields(const core::ControllerConfig& c) {
  loading_ = true;
  const auto& t = c.trajectory;
  kd_->setValue(c.stiffness_nm_per_rad);
  bd_->setValue(c.damping_nms_per_rad);
  support_->setValue(100.0 * c.arm_support);
  observer_->setChecked(c.observe_friction);
  viscous_->setValue(c.resist.viscous_nms_per_rad);
  constant_->setValue(c.resist.constant_nm);
  const int motion = motion_box_->findData(static_cast<int>(t.kind));
  if (motion >= 0) motion_box_->setCurrentIndex(motion);
  q0_->setValue(radToDeg(c.mode == core::ControlMode::kPatientInCharge ? t.q_from_rad : t.q0_rad));
  amplitude_->setValue(radToDeg(t.qm_rad));
  frequency_->setValue(t.omega_start_rad_s / kTwoPi);
  final_frequency_->setValue(t.omega_end_rad_s / kTwoPi);
  duration_->setValue(t.duration_s);
  {
    const QSignalBlocker block(repetitions_);
    repetitions_->setValue(
        std::max(1, static_cast<int>(std::lround(t.duration_s * t.omega_start_rad_s / kTwoPi))));
  }
  pneumatic_box_->setCurrentIndex(pneumatic_box_->findData(static_cast<int>(c.pneumatic.mode)));
  cocontraction_->setValue(c.pneumatic.cocontraction_kpa);
  balance_q0_->setValue(radToDeg(c.pneumatic.balance_q0_rad));
  pa_->setValue(c.pneumatic.pa_kpa);
  pb_->setValue(c.pneumatic.pb_kpa);
  loading_ = false;
  updateVisibility();
}

core::ControllerConfig ParametersPanel::config() const {
  core::ControllerConfig c = configs_[static_cast<std::size_t>(modeIndex(mode_))];
  c.mode = mode_;
  c.use_arm_load = arm_load_;
  c.stiffness_nm_per_rad = kd_->value();
  c.damping_nms_per_rad = bd_->value();
  const bool robot_leads = mode_ == core::ControlMode::kRobotInCharge;
  c.arm_support = robot_leads ? 0.0 : support_->value() / 100.0;
  c.observe_friction = !robot_leads && observer_->isChecked();
  c.resist.viscous_nms_per_rad = viscous_->value();
  c.resist.constant_nm = constant_->value();
  auto& t = c.trajectory;
  if (mode_ == core::ControlMode::kPatientInCharge) {
    t.kind = core::TrajectoryKind::kHold;
    t.q_from_rad = degToRad(q0_->value());
    t.q0_rad = t.q_from_rad;
  } else {
    t.kind = static_cast<core::TrajectoryKind>(motion_box_->currentData().toInt());
    t.q0_rad = degToRad(q0_->value());
    t.q_from_rad = t.q0_rad;
    t.qm_rad = degToRad(amplitude_->value());
    t.omega_start_rad_s = frequency_->value() * kTwoPi;
    t.omega_end_rad_s = final_frequency_->value() * kTwoPi;
    const bool by_repetitions =
        t.kind == core::TrajectoryKind::kHarmonic && length_box_->currentIndex() == 0;
    t.duration_s =
        by_repetitions ? repetitions_->value() * kTwoPi / t.omega_start_rad_s : duration_->value();
    core::fadeOverOnePeriod(t);
  }
  c.pneumatic.mode = static_cast<core::PneumaticMode>(pneumatic_box_->currentData().toInt());
  c.pneumatic.cocontraction_kpa = cocontraction_->value();
  c.pneumatic.balance_q0_rad = degToRad(balance_q0_->value());
  c.pneumatic.pa_kpa = pa_->value();
  c.pneumatic.pb_kpa = pb_->value();
  return c;
}

void ParametersPanel::storeFields() {
  if (loading_) return;
  configs_[static_cast<std::size_t>(modeIndex(mode_))] = config();
  revalidate();
}

void ParametersPanel::updateVisibility() {
  const bool patient = mode_ == core::ControlMode::kPatientInCharge;
  resist_->setVisible(mode_ == core::ControlMode::kAssistResist);
  // Robot in charge carries the whole arm (a relaxed one) or follows its plan: no support knob.
  if (auto* form = qobject_cast<QFormLayout*>(impedance_->layout())) {
    form->setRowVisible(support_, mode_ != core::ControlMode::kRobotInCharge);
    form->setRowVisible(observer_, mode_ != core::ControlMode::kRobotInCharge);
  }
  trajectory_->setTitle(patient ? tr("Spring centre") : tr("Trajectory"));
  const bool sweep =
      motion_box_->currentData().toInt() == static_cast<int>(core::TrajectoryKind::kSweep);
  const bool reps = !sweep && length_box_->currentIndex() == 0;
  auto* tf = qobject_cast<QFormLayout*>(trajectory_->layout());
  tf->setRowVisible(motion_box_, !patient);
  tf->setRowVisible(amplitude_, !patient);
  tf->setRowVisible(frequency_, !patient);
  tf->setRowVisible(final_frequency_, !patient && sweep);
  tf->setRowVisible(length_box_, !patient && !sweep);
  tf->setRowVisible(repetitions_, !patient && reps);
  tf->setRowVisible(duration_, !patient && !reps);
  if (auto* label = qobject_cast<QLabel*>(tf->labelForField(frequency_))) {
    label->setText(sweep ? tr("Start frequency") : tr("Frequency"));
  }
  if (auto* label = qobject_cast<QLabel*>(tf->labelForField(q0_))) {
    label->setText(patient ? tr("Centre q0 (with Kd > 0)") : tr("Centre q0"));
  }
  const auto pm = static_cast<core::PneumaticMode>(pneumatic_box_->currentData().toInt());
  auto* pf = qobject_cast<QFormLayout*>(pneumatics_->layout());
  pf->setRowVisible(cocontraction_, pm != core::PneumaticMode::kFixed);
  pf->setRowVisible(balance_q0_, pm == core::PneumaticMode::kGravityBalance);
  pf->setRowVisible(balance_label_, pm == core::PneumaticMode::kGravityBalance);
  pf->setRowVisible(pa_, pm == core::PneumaticMode::kFixed);
  pf->setRowVisible(pb_, pm == core::PneumaticMode::kFixed);
  const double kd_max = core::maxStiffness(mode_, joint_.ratings);
  kd_->setHint(tr("0 – %1 in this mode").arg(QLocale().toString(kd_max, 'f', 0)));
}

QString ParametersPanel::balanceText(const core::ControllerConfig& c) const {
  const auto& g = joint_.params.geometry;
  const core::LoadParams& load =
      c.use_arm_load ? joint_.loads.exoskeleton_with_arm : joint_.loads.exoskeleton;
  const core::PressurePair p = core::balanceGravity(
      joint_.params.pneumatics, g.pulley_radius_m, {g.bundle_q_min_rad, g.bundle_q_max_rad}, load,
      gravity_m_s2_, c.pneumatic.balance_q0_rad, c.pneumatic.cocontraction_kpa);
  QString text =
      tr("→ pa = %1 kPa, pb = %2 kPa (Qp = %3 N·m)")
          .arg(QLocale().toString(p.pa_kpa, 'f', 0), QLocale().toString(p.pb_kpa, 'f', 0),
               QLocale().toString(p.qp_nm, 'f', 2));
  if (p.saturated) text += tr("; the muscles cannot balance all of it here");
  return text;
}

FieldRow* ParametersPanel::fieldFor(const QString& sentence) const {
  const QString field = sentence.section(QStringLiteral(" = "), 0, 0);
  const bool reps = length_box_->currentIndex() == 0;
  if (field == QLatin1String("stiffness Kd")) return kd_;
  if (field == QLatin1String("damping Bd")) return bd_;
  if (field == QLatin1String("arm-weight support")) return support_;
  if (field == QLatin1String("resistive viscosity")) return viscous_;
  if (field == QLatin1String("resistive torque")) return constant_;
  if (field == QLatin1String("co-contraction pressure")) return cocontraction_;
  if (field == QLatin1String("pa")) return pa_;
  if (field == QLatin1String("pb")) return pb_;
  if (field == QLatin1String("balance position q0")) return balance_q0_;
  if (field == QLatin1String("hold position")) return q0_;
  if (field.startsWith(QLatin1String("amplitude")) ||
      field.startsWith(QLatin1String("lowest angle")) ||
      field.startsWith(QLatin1String("highest angle"))) {
    return amplitude_;
  }
  if (field.startsWith(QLatin1String("the motion's peak velocity"))) {  // qm w_max, #16
    const auto kind = static_cast<core::TrajectoryKind>(motion_box_->currentData().toInt());
    return kind == core::TrajectoryKind::kSweep ? final_frequency_ : frequency_;
  }
  if (field == QLatin1String("frequency")) return frequency_;
  if (field == QLatin1String("final frequency")) return final_frequency_;
  if (field == QLatin1String("duration") && !reps) return duration_;
  return nullptr;
}

void ParametersPanel::revalidate() {
  const core::ControllerConfig c = config();
  balance_label_->setText(balanceText(c));
  for (FieldRow* f : {kd_, bd_, support_, viscous_, constant_, q0_, amplitude_, frequency_,
                      final_frequency_, duration_, cocontraction_, balance_q0_, pa_, pb_}) {
    f->setError({});
  }
  const auto why = checker_ ? checker_(c) : std::nullopt;
  refusal_ = why.value_or(QString());
  if (why) {
    const QString sentence = tr("Cannot be applied: %1.").arg(*why);
    if (FieldRow* f = fieldFor(*why)) f->setError(sentence);
    state_->setText(sentence);
  } else if (pending()) {
    state_->setText(tr("Changed: press Apply to use these settings."));
  } else {
    state_->setText(tr("In force."));
  }
  state_->setStyleSheet(why ? QStringLiteral("color: #d1453b;") : QString());
  apply_->setEnabled(!why && pending());
  revert_->setEnabled(pending());
}

bool ParametersPanel::pending() const {
  // The load follows who is in the exoskeleton (the session bar), not an edit of the settings.
  core::ControllerConfig in_force = applied_;
  in_force.use_arm_load = arm_load_;
  return !core::diffConfigs(in_force, config()).empty();
}

void ParametersPanel::requestApply() {
  revalidate();
  if (!apply_->isEnabled()) return;
  Q_EMIT applyRequested(config());
}

}  // namespace hybridarm::ui
