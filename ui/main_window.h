#pragma once
/// The application's main window. It composes panels and nothing else. GUI thread only.

#include <QMainWindow>

#include "core/profile/device_profile.h"

namespace hybridarm::ui {

class PaperFiguresPanel;

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  MainWindow(const core::DeviceProfile& profile, const QString& profile_source,
             QWidget* parent = nullptr);

  [[nodiscard]] PaperFiguresPanel* paperFigures() const { return paper_figures_; }

 private:
  PaperFiguresPanel* paper_figures_;
};

}  // namespace hybridarm::ui
