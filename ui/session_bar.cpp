#include "ui/session_bar.h"

#include <QComboBox>
#include <QGridLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QStandardItemModel>

#include "ui/patient_dialog.h"
#include "ui/session_database.h"

namespace hybridarm::ui {

SessionBar::SessionBar(SessionDatabase& database, QWidget* parent)
    : QWidget(parent),
      database_(database),
      patient_(new QComboBox(this)),
      new_patient_(new QPushButton(tr("New patient…"), this)),
      therapist_(new QLineEdit(this)),
      device_(new QComboBox(this)),
      simulated_(new QComboBox(this)),
      profile_(new QLabel(this)),
      choose_profile_(new QPushButton(tr("Choose…"), this)) {
  patient_->setMinimumWidth(190);
  patient_->setToolTip(
      tr("The patient this session is for (pseudonymous code, and name if one was given)"));
  therapist_->setPlaceholderText(tr("your name"));
  therapist_->setToolTip(tr("Recorded with the session and with every change of settings"));
  therapist_->setMinimumWidth(150);

  fillDeviceChoices();
  layOut();

  connect(new_patient_, &QPushButton::clicked, this, &SessionBar::createPatient);
  connect(choose_profile_, &QPushButton::clicked, this, &SessionBar::profileChooseRequested);
  connect(device_, &QComboBox::currentIndexChanged, this, [this] {
    // Nobody sits in a simulation when the real exoskeleton is chosen.
    simulated_->setEnabled(device_->isEnabled() && device() != core::DeviceKind::kCan);
  });
  connect(simulated_, &QComboBox::currentIndexChanged, this,
          [this] { Q_EMIT simulatedPatientChanged(simulatedPatient()); });
  // Only a choice the therapist made stays when the mode changes (suggestSimulatedPatient()).
  connect(simulated_, &QComboBox::activated, this, [this] { patient_chosen_ = true; });
  connect(&database_, &SessionDatabase::changed, this, &SessionBar::reloadPatients);
  reloadPatients();
}

void SessionBar::fillDeviceChoices() {
  device_->addItem(tr("Simulated exoskeleton"), static_cast<int>(core::DeviceKind::kSimulated));
  device_->setItemData(0, tr("The built-in simulation of the joint and the patient"),
                       Qt::ToolTipRole);
  device_->addItem(tr("Emulated CAN bus"), static_cast<int>(core::DeviceKind::kEmulatedCan));
  device_->setItemData(
      1,
      tr("The complete CANopen path to emulated drive and valve nodes that run the "
         "simulation: for training and for checking the bus without hardware"),
      Qt::ToolTipRole);
  device_->addItem(tr("Exoskeleton (CAN bus)"), static_cast<int>(core::DeviceKind::kCan));
  device_->setItemData(2, tr("The real exoskeleton on the device profile's CAN interface"),
                       Qt::ToolTipRole);
  // The named scenarios of docs/simulation.md "Simulated patients" (#16).
  const auto scenario = [this](const QString& text, core::SimulatedPatientKind kind,
                               const QString& tip) {
    simulated_->addItem(text, static_cast<int>(kind));
    simulated_->setItemData(simulated_->count() - 1, tip, Qt::ToolTipRole);
  };
  scenario(tr("Cooperative patient"), core::SimulatedPatientKind::kCooperative,
           tr("Goes with the session's motion, a reaction late"));
  scenario(tr("Relaxed arm"), core::SimulatedPatientKind::kRelaxedArm,
           tr("The exoskeleton carries a relaxed arm: the usual case for robot in charge"));
  scenario(tr("Resisting patient"), core::SimulatedPatientKind::kResisting,
           tr("Holds the arm where the session starts, against the device"));
  scenario(tr("Spasm"), core::SimulatedPatientKind::kSpasm,
           tr("A relaxed arm that contracts suddenly with 15 N·m, 3 s into the session"));
  scenario(tr("Exoskeleton alone"), core::SimulatedPatientKind::kNobody,
           tr("Nobody in the exoskeleton"));
  simulated_->setToolTip(tr("Who is in the simulated exoskeleton"));
  profile_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  choose_profile_->setToolTip(tr("Load another device profile (JSON)"));
}

void SessionBar::layOut() {
  auto* grid = new QGridLayout(this);
  grid->setContentsMargins(0, 0, 0, 0);
  grid->setHorizontalSpacing(8);
  int col = 0;
  const auto add = [&](const QString& label, QWidget* w, int stretch) {
    auto* l = new QLabel(label, this);
    l->setBuddy(w);
    grid->addWidget(l, 0, col++);
    grid->addWidget(w, 0, col);
    grid->setColumnStretch(col++, stretch);
  };
  add(tr("&Patient"), patient_, 2);
  grid->addWidget(new_patient_, 0, col++);
  add(tr("&Therapist"), therapist_, 2);
  add(tr("&Device"), device_, 1);
  add(tr("&In the simulation"), simulated_, 1);
  add(tr("Profile"), profile_, 1);
  grid->addWidget(choose_profile_, 0, col++);
}

void SessionBar::reloadPatients() {
  const QString current = patientCode();
  const QSignalBlocker block(patient_);
  patient_->clear();
  if (!database_.available()) {
    patient_->addItem(tr("(no database)"), QVariant::fromValue<qint64>(0));
    return;
  }
  patient_->addItem(tr("Choose a patient…"), QVariant::fromValue<qint64>(0));
  for (const core::Patient& p : database_.patients()) {
    const QString code = QString::fromStdString(p.info.code);
    const QString label =
        p.info.name.empty() ? code : tr("%1 — %2").arg(code, QString::fromStdString(p.info.name));
    patient_->addItem(label, QVariant::fromValue<qint64>(p.id));
    patient_->setItemData(patient_->count() - 1, code, Qt::UserRole + 1);
  }
  selectPatient(current);
}

void SessionBar::selectPatient(const QString& code) {
  for (int i = 1; i < patient_->count(); ++i) {
    if (patient_->itemData(i, Qt::UserRole + 1).toString() == code) {
      patient_->setCurrentIndex(i);
      return;
    }
  }
}

std::int64_t SessionBar::patientId() const { return patient_->currentData().value<qint64>(); }

QString SessionBar::patientCode() const {
  return patient_->currentData(Qt::UserRole + 1).toString();
}

QString SessionBar::therapist() const { return therapist_->text().trimmed(); }

core::SimulatedPatientKind SessionBar::simulatedPatient() const {
  return static_cast<core::SimulatedPatientKind>(simulated_->currentData().toInt());
}

core::DeviceKind SessionBar::device() const {
  return static_cast<core::DeviceKind>(device_->currentData().toInt());
}

void SessionBar::setDevice(core::DeviceKind kind) {
  device_->setCurrentIndex(device_->findData(static_cast<int>(kind)));
}

void SessionBar::setTherapist(const QString& name) { therapist_->setText(name); }

void SessionBar::setSimulatedPatient(core::SimulatedPatientKind patient) {
  const int i = simulated_->findData(static_cast<int>(patient));
  if (i < 0) return;  // a scenario the GUI does not offer (the paper's active patient)
  simulated_->setCurrentIndex(i);
  patient_chosen_ = true;
}

void SessionBar::suggestSimulatedPatient(core::SimulatedPatientKind patient) {
  if (patient_chosen_) return;
  const int i = simulated_->findData(static_cast<int>(patient));
  if (i >= 0) simulated_->setCurrentIndex(i);
}

void SessionBar::setProfile(const QString& name, const QString& source, const QString& sha256) {
  // Twelve hex digits tell two profiles apart at a glance; the tooltip has all 64 to compare
  // with a session's record.
  profile_->setText(tr("%1 · %2").arg(name, sha256.left(12)));
  profile_->setToolTip(tr("%1\nSHA-256 %2").arg(source, sha256));
}

void SessionBar::setLocked(bool locked) {
  for (QWidget* w : std::initializer_list<QWidget*>{patient_, new_patient_, therapist_, device_,
                                                    simulated_, choose_profile_}) {
    w->setEnabled(!locked);
  }
  if (!locked && device() == core::DeviceKind::kCan) simulated_->setEnabled(false);
}

bool SessionBar::createPatient() {
  PatientDialog dialog(database_, this);
  if (dialog.exec() != QDialog::Accepted || !dialog.createdId()) return false;
  reloadPatients();
  selectPatient(dialog.codeEdit()->text().trimmed());
  return true;
}

}  // namespace hybridarm::ui
