#pragma once
/// The application's main window. It composes the panels and nothing else: the session bar and
/// the always-visible therapy controls (Start, Stop, Emergency stop, the fault banner) above
/// four tabs (Therapy: mode, settings and live plots; Review; Progress; Paper figures), the status
/// bar, and the menus. The panels talk to the session controller through the connections made here.
/// Geometry, the open tab and the session bar's choices persist in QSettings. GUI thread only.

#include <QMainWindow>

#include <cstdint>
#include <optional>

#include "core/session/arm_calibration.h"
#include "core/session/session_request.h"
#include "ui/plot_style.h"
#include "ui/session_controller.h"

class QMenu;
class QTabWidget;

namespace hybridarm::ui {

class FacadeAdapter;
class PaperFiguresPanel;
class ProgressPanel;
class ReviewPanel;
class SessionBar;
class SessionController;
class SessionDatabase;
class SessionStatusBar;
class TherapyControls;
class TherapyPage;

/// What became of a profile file the therapist chose (MainWindow::offerProfile()).
enum class ProfileOffer : std::uint8_t {
  kRefused,    ///< not a valid profile, or a session runs (the notice says why)
  kCancelled,  ///< the therapist declined: nothing changed
  kInForce,    ///< used until the application closes; the default is unchanged
  kDefault,    ///< used, and remembered as the default for every start
};

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  MainWindow(SessionController& controller, FacadeAdapter& adapter, SessionDatabase& database,
             QWidget* parent = nullptr);

  [[nodiscard]] SessionBar* sessionBar() const noexcept { return session_bar_; }
  [[nodiscard]] TherapyControls* therapyControls() const noexcept { return controls_; }
  [[nodiscard]] TherapyPage* therapyPage() const noexcept { return therapy_; }
  [[nodiscard]] ReviewPanel* reviewPanel() const noexcept { return review_; }
  [[nodiscard]] ProgressPanel* progressPanel() const noexcept { return progress_; }
  [[nodiscard]] PaperFiguresPanel* paperFigures() const noexcept { return paper_figures_; }
  [[nodiscard]] SessionStatusBar* sessionStatusBar() const noexcept { return status_; }
  [[nodiscard]] QTabWidget* tabs() const noexcept { return tabs_; }

  /// Starts a session with what the session bar and the settings hold (as Start does); the
  /// reason when it is refused (also shown to the therapist).
  std::optional<QString> startFromPanels();
  /// The simulated arm and friction of the next sessions on a simulated device (#20); says so in
  /// the notice line. Session ▸ Simulated arm… sets it through SimulatedArmDialog.
  void setPlantTruth(const core::PlantTruth& truth);
  [[nodiscard]] const core::PlantTruth& plantTruth() const noexcept { return plant_truth_; }
  /// Calibrates the arm of the session bar's patient over `range` (#20): the bar's therapist,
  /// device and the simulated arm, as for a session.
  std::optional<QString> startCalibration(const core::CalibrationRange& range);
  void restoreSettings();
  void saveSettings() const;
  /// Loads the profile file at `path` and asks (modal, object name "profileConfirmation", buttons
  /// "makeDefault" and "useOnce") whether to use it and whether it becomes the default
  /// (QSettings "device/profile") (#16). The Session bar's Choose… opens a file dialog for it.
  ProfileOffer offerProfile(const QString& path);

 protected:
  void closeEvent(QCloseEvent* event) override;

 private:
  void connectPanels();
  void buildMenus();
  void buildSessionMenu(QMenu& session);
  void buildViewMenu(QMenu& view);
  void buildHelpMenu(QMenu& help);
  void chooseProfile();
  void setTheme(Theme theme);
  void chooseSimulatedArm();
  [[nodiscard]] SessionSetup setupFromBar() const;
  /// Session ▸ Safety limits…: the next session's velocity limit and interaction threshold.
  void chooseSessionLimits();
  /// Session ▸ Calibrate arm…: the range, then startCalibration().
  void chooseCalibration();

  SessionController& controller_;
  FacadeAdapter& adapter_;
  SessionDatabase& database_;
  SessionBar* session_bar_;
  TherapyControls* controls_;
  QTabWidget* tabs_;
  TherapyPage* therapy_;
  ReviewPanel* review_;
  ProgressPanel* progress_;
  PaperFiguresPanel* paper_figures_;
  SessionStatusBar* status_;
  core::PlantTruth plant_truth_;  // the simulated arm for the next session (#20)
  bool close_after_stop_ = false;
};

}  // namespace hybridarm::ui
