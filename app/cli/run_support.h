#pragma once
/// What the commands that run a session (`run`, `calibrate`) share: the stop signals, the
/// options of the simulated plant's truth, and the database a session is recorded into. Qt Core
/// for the command line only.

#include <QCommandLineParser>
#include <QString>

#include <atomic>
#include <csignal>
#include <cstdint>
#include <memory>
#include <vector>

#include "app/session/run_request.h"
#include "core/session/session_request.h"
#include "core/store/session_store.h"

namespace hybridarm::app {

/// Set by SIGINT or SIGTERM while a StopSignals is installed: the session winds down as Stop does
/// (#16), with the supervisor's stop ramp and the safe frame, and the record closes as stopped.
extern std::atomic<bool> g_stop_signal;
/// The signal that set g_stop_signal.
extern std::atomic<int> g_signal_number;

/// Installs the handlers for a run, and restores the previous ones when it ends.
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

/// `--name VALUE` (value and fallback may be null: a flag).
void addOption(QCommandLineParser& p, const char* name, const char* help,
               const char* value = nullptr, const char* fallback = nullptr);

/// The simulated plant's own arm and friction (#20), where they differ from the profile's:
/// --arm-mass-kg, --arm-com-m, --arm-inertia, --friction-scale, --coulomb-friction,
/// --viscous-friction.
void addPlantTruthOptions(QCommandLineParser& p);
void readPlantTruth(const QCommandLineParser& p, core::PlantTruth& t);

/// What `run` and `calibrate` read alike: --plant, --realtime, --seed, the session's limits
/// (--velocity-limit, --interaction-limit) and the simulated plant's truth, which the real
/// exoskeleton refuses. Throws UsageError with the option's name.
void readDeviceOptions(const QCommandLineParser& p, RunRequest& r);

/// The database side of a recorded run: opens (or creates) the store, closes sessions a crash
/// left open, finds or creates the patient.
struct CliRecording {
  std::unique_ptr<core::SessionStore> store;
  std::int64_t patient_id = 0;
  std::vector<std::int64_t> recovered;
};

/// Throws UsageError for an empty code, core::StoreError when the database cannot be used.
CliRecording openRecording(const QString& db, const QString& patient_code);

}  // namespace hybridarm::app
