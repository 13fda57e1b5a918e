#pragma once
/// The application's objects, built in one place and passed to each other by constructor: the
/// plant factory of the session service (the same the CLI uses), the session database, the facade
/// adapter, the session controller, the application-wide e-stop keys and the main window. main()
/// builds one; the UI tests and benchmarks build the same thing around a temporary database.
/// Declared in construction order, so they are destroyed in reverse: the window first, then the
/// controller (which ends a running session and its record), then the database. GUI thread only.

#include <filesystem>
#include <memory>

#include "app/session/device_plant_factory.h"
#include "ui/emergency_stop_filter.h"
#include "ui/facade_adapter.h"
#include "ui/main_window.h"
#include "ui/session_controller.h"
#include "ui/session_database.h"

namespace hybridarm::app {

/// Where the database lives by default: QStandardPaths::AppDataLocation/hybridarm.sqlite.
[[nodiscard]] std::filesystem::path defaultDatabasePath();

class GuiApp {
 public:
  GuiApp(ui::ProfileChoice profile, const std::filesystem::path& database_path);
  GuiApp(const GuiApp&) = delete;
  GuiApp& operator=(const GuiApp&) = delete;
  ~GuiApp();

  [[nodiscard]] ui::MainWindow& window() noexcept { return *window_; }
  [[nodiscard]] ui::SessionController& controller() noexcept { return controller_; }
  [[nodiscard]] ui::FacadeAdapter& adapter() noexcept { return adapter_; }
  [[nodiscard]] ui::SessionDatabase& database() noexcept { return database_; }
  [[nodiscard]] ui::EmergencyStopFilter& emergencyKeys() noexcept { return emergency_keys_; }

  /// Creates (or reuses) the patient `code` and starts a session with the panels' settings.
  /// The reason when it cannot.
  std::optional<QString> startDemoSession(const QString& code, const QString& therapist);
  /// SIGINT, SIGTERM (#16): a running session ends as Stop does (the supervisor's stop ramp, the
  /// safe frame, the record closed as stopped), then the event loops exit with 0; at once when
  /// no session is open. Asks nothing: nobody may be there to answer.
  void stopAndQuit();

 private:
  DevicePlantFactory plants_;
  ui::SessionDatabase database_;
  ui::FacadeAdapter adapter_;
  ui::SessionController controller_;
  ui::EmergencyStopFilter emergency_keys_;
  std::unique_ptr<ui::MainWindow> window_;
  bool quitting_ = false;
};

}  // namespace hybridarm::app
