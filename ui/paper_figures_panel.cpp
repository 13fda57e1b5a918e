#include "ui/paper_figures_panel.h"

#include <qcustomplot.h>

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QVBoxLayout>

#include "ui/figure_plot.h"

namespace hybridarm::ui {
namespace {

QDoubleSpinBox* makeSpin(QWidget* parent, double lo, double hi, double value, double step,
                         const QString& suffix) {
  auto* s = new QDoubleSpinBox(parent);
  s->setRange(lo, hi);
  s->setDecimals(1);
  s->setSingleStep(step);
  s->setValue(value);
  s->setSuffix(suffix);
  s->setKeyboardTracking(false);
  return s;
}

}  // namespace

PaperFiguresPanel::PaperFiguresPanel(core::JointProfile joint, double gravity_m_s2, QWidget* parent)
    : QWidget(parent), joint_(std::move(joint)), gravity_m_s2_(gravity_m_s2) {
  const core::ReproductionOptions defaults;
  const double max_a = joint_.params.pneumatics.bundle_a.max_pressure_kpa;
  const double max_b = joint_.params.pneumatics.bundle_b.max_pressure_kpa;
  figure_box_ = new QComboBox(this);
  gear_ratio_ = makeSpin(this, 1.0, 500.0, defaults.patient_gear_ratio, 1.0, QString());
  patient_pa_ = makeSpin(this, 0.0, max_a, defaults.patient_pa_kpa, 5.0, tr(" kPa"));
  patient_pb_ = makeSpin(this, 0.0, max_b, defaults.patient_pb_kpa, 5.0, tr(" kPa"));
  robot_pa_ = makeSpin(this, 0.0, max_a, defaults.robot_pa_kpa, 10.0, tr(" kPa"));
  robot_pb_ = makeSpin(this, 0.0, max_b, defaults.robot_pb_kpa, 10.0, tr(" kPa"));
  plot_ = new QCustomPlot(this);
  plot_->setInteractions(QCP::iRangeDrag | QCP::iRangeZoom);
  plot_->setMinimumSize(640, 400);
  claims_ = new QLabel(this);
  claims_->setTextFormat(Qt::RichText);
  claims_->setWordWrap(true);

  auto* form = new QFormLayout;
  form->addRow(tr("Figure"), figure_box_);
  form->addRow(tr("Gear ratio n (patient in charge)"), gear_ratio_);
  form->addRow(tr("pa, patient in charge"), patient_pa_);
  form->addRow(tr("pb, patient in charge"), patient_pb_);
  form->addRow(tr("pa, robot in charge"), robot_pa_);
  form->addRow(tr("pb, robot in charge"), robot_pb_);
  auto* side = new QVBoxLayout;
  side->addLayout(form);
  side->addWidget(claims_);
  side->addStretch();
  auto* layout = new QHBoxLayout(this);
  layout->addLayout(side);
  layout->addWidget(plot_, 1);

  for (auto* spin : {gear_ratio_, patient_pa_, patient_pb_, robot_pa_, robot_pb_}) {
    connect(spin, &QDoubleSpinBox::valueChanged, this, &PaperFiguresPanel::recompute);
  }
  recompute();
  for (const auto& f : reproduction_.figures) {
    figure_box_->addItem(QString::fromStdString(f.title), QString::fromStdString(f.id));
  }
  connect(figure_box_, &QComboBox::currentIndexChanged, this, &PaperFiguresPanel::showSelected);
  showSelected();
}

void PaperFiguresPanel::selectFigure(const QString& id) {
  const int index = figure_box_->findData(id);
  if (index >= 0) figure_box_->setCurrentIndex(index);
}

void PaperFiguresPanel::recompute() {
  core::ReproductionOptions options;
  options.patient_gear_ratio = gear_ratio_->value();
  options.patient_pa_kpa = patient_pa_->value();
  options.patient_pb_kpa = patient_pb_->value();
  options.robot_pa_kpa = robot_pa_->value();
  options.robot_pb_kpa = robot_pb_->value();
  reproduction_ = core::reproducePaper(joint_, gravity_m_s2_, options);

  QString html = QStringLiteral("<b>%1</b><table cellspacing=4>").arg(tr("The paper's claims"));
  for (const auto& c : reproduction_.claims) {
    html += QStringLiteral("<tr><td>%1%2</td><td>%3 = %4 N m</td><td>%5</td></tr>")
                .arg(QString::fromStdString(c.statement),
                     c.alternative ? tr(" (alternative)") : QString(),
                     QString::fromStdString(c.series), QString::number(c.computed_peak, 'f', 3),
                     c.holds() ? tr("<span style='color:#009e73'>holds</span>")
                               : tr("<span style='color:#d55e00'>does not hold</span>"));
  }
  html += QStringLiteral("</table>");
  claims_->setText(html);
  if (figure_box_->count() > 0) showSelected();
}

void PaperFiguresPanel::showSelected() {
  const auto* figure = reproduction_.find(figure_box_->currentData().toString().toStdString());
  if (figure != nullptr) showFigure(*plot_, *figure);
}

}  // namespace hybridarm::ui
