#include "ui/main_window.h"

#include <QStatusBar>
#include <QTabWidget>

#include "ui/paper_figures_panel.h"

namespace hybridarm::ui {

MainWindow::MainWindow(const core::DeviceProfile& profile, const QString& profile_source,
                       QWidget* parent)
    : QMainWindow(parent) {
  setWindowTitle(tr("HybridArm"));
  auto* tabs = new QTabWidget(this);
  const auto* joint = profile.findJoint("J2");
  paper_figures_ = new PaperFiguresPanel(joint != nullptr ? *joint : profile.joints.front(),
                                         profile.gravity_m_s2, tabs);
  tabs->addTab(paper_figures_, tr("Paper figures"));
  setCentralWidget(tabs);
  statusBar()->showMessage(tr("Device profile: %1 (%2)")
                               .arg(QString::fromStdString(profile.name), profile_source));
}

}  // namespace hybridarm::ui
