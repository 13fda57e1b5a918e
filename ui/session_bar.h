#pragma once
/// Who and what the session is for: the patient (chosen from the database, or created), the
/// therapist, the device (the simulated exoskeleton, the emulated CAN bus, or the real exoskeleton
/// on the profile's CAN interface), who sits in the simulation, and the device profile. Locked
/// while a session runs.
/// GUI thread only.

#include <QWidget>

#include <cstdint>

#include "core/session/session_request.h"

class QComboBox;
class QLabel;
class QLineEdit;
class QPushButton;

namespace hybridarm::ui {

class SessionDatabase;

class SessionBar : public QWidget {
  Q_OBJECT

 public:
  SessionBar(SessionDatabase& database, QWidget* parent = nullptr);

  [[nodiscard]] std::int64_t patientId() const;
  [[nodiscard]] QString patientCode() const;
  [[nodiscard]] QString therapist() const;
  [[nodiscard]] core::SimulatedPatientKind simulatedPatient() const;
  [[nodiscard]] core::DeviceKind device() const;

  void reloadPatients();
  /// Selects the patient with `code` if it exists.
  void selectPatient(const QString& code);
  void setTherapist(const QString& name);
  /// The therapist's (or the saved) choice: it stays when the mode changes.
  void setSimulatedPatient(core::SimulatedPatientKind patient);
  /// The mode's usual patient (a relaxed arm for robot in charge, else a cooperative one), unless
  /// the therapist chose one.
  void suggestSimulatedPatient(core::SimulatedPatientKind patient);
  void setDevice(core::DeviceKind kind);
  /// The profile in force: its name and the start of its SHA-256 (the hash the session record
  /// keeps, core::profileSha256()), the whole hash and the source in the tooltip.
  void setProfile(const QString& name, const QString& source, const QString& sha256);
  /// Locks the choices during a session.
  void setLocked(bool locked);
  /// Opens the new-patient dialog; returns whether one was created.
  bool createPatient();

  [[nodiscard]] QComboBox* patientBox() const noexcept { return patient_; }
  [[nodiscard]] QLineEdit* therapistEdit() const noexcept { return therapist_; }
  [[nodiscard]] QComboBox* deviceBox() const noexcept { return device_; }
  [[nodiscard]] QLabel* profileLabel() const noexcept { return profile_; }

 signals:
  void simulatedPatientChanged(hybridarm::core::SimulatedPatientKind patient);
  void profileChooseRequested();

 private:
  void fillDeviceChoices();
  void layOut();
  SessionDatabase& database_;
  bool patient_chosen_ = false;
  QComboBox* patient_;
  QPushButton* new_patient_;
  QLineEdit* therapist_;
  QComboBox* device_;
  QComboBox* simulated_;
  QLabel* profile_;
  QPushButton* choose_profile_;
};

}  // namespace hybridarm::ui
