#include "ui/figure_plot.h"

#include <qcustomplot.h>

#include <array>

namespace hybridarm::ui {
namespace {

// Okabe-Ito palette: distinguishable for the common forms of colour blindness.
constexpr std::array<QRgb, 6> kPalette{0xff0072b2, 0xffd55e00, 0xff009e73,
                                       0xffcc79a7, 0xffe69f00, 0xff56b4e9};

QVector<double> toQVector(const std::vector<double>& v) { return {v.begin(), v.end()}; }

}  // namespace

void showFigure(QCustomPlot& plot, const core::Figure& figure) {
  plot.clearGraphs();
  plot.clearItems();
  while (plot.plotLayout()->rowCount() > 1) {
    plot.plotLayout()->removeAt(0);
    plot.plotLayout()->simplify();
  }
  plot.plotLayout()->insertRow(0);
  auto* title = new QCPTextElement(&plot, QString::fromStdString(figure.title),
                                   QFont(plot.font().family(), 12, QFont::Bold));
  plot.plotLayout()->addElement(0, 0, title);

  const QVector<double> t = toQVector(figure.t_s);
  std::size_t colour = 0;
  std::size_t alt_colour = 0;
  for (const auto& s : figure.series) {
    QCPGraph* g = plot.addGraph();
    g->setData(t, toQVector(s.values), true);
    g->setName(QString::fromStdString(s.label));
    QPen pen(
        QColor::fromRgb(kPalette[(s.alternative ? alt_colour++ + 3 : colour++) % kPalette.size()]));
    pen.setWidthF(s.alternative ? 1.6 : 2.0);
    if (s.alternative) pen.setStyle(Qt::DashLine);
    g->setPen(pen);
  }
  for (const auto& ref : figure.references) {
    auto* line = new QCPItemStraightLine(&plot);
    line->point1->setCoords(0.0, ref.value);
    line->point2->setCoords(1.0, ref.value);
    line->setPen(QPen(QColor(120, 120, 120), 1.2, Qt::DotLine));
    if (!ref.label.empty()) {
      auto* text = new QCPItemText(&plot);
      text->setPositionAlignment(Qt::AlignLeft | Qt::AlignBottom);
      text->position->setType(QCPItemPosition::ptPlotCoords);
      text->position->setCoords(figure.t_s.empty() ? 0.0 : figure.t_s.front(), ref.value);
      text->setText(QString::fromStdString(ref.label));
      text->setColor(QColor(90, 90, 90));
    }
  }
  plot.xAxis->setLabel(QStringLiteral("time t [s]"));
  plot.yAxis->setLabel(QString::fromStdString(figure.y_label));
  plot.legend->setVisible(true);
  plot.legend->setFont(QFont(plot.font().family(), 9));
  plot.axisRect()->insetLayout()->setInsetAlignment(0, Qt::AlignBottom | Qt::AlignLeft);
  plot.rescaleAxes();
  // Keep the reference lines in view and leave head-room for the legend.
  QCPRange y = plot.yAxis->range();
  for (const auto& ref : figure.references) y.expand(ref.value);
  const double margin = 0.08 * y.size();
  plot.yAxis->setRange(y.lower - 3.0 * margin, y.upper + margin);
  plot.replot();
}

bool renderFigurePng(const core::Figure& figure, const QString& path, int width, int height,
                     QString* error) {
  QCustomPlot plot;
  plot.resize(width, height);
  showFigure(plot, figure);
  if (!plot.savePng(path, width, height, 1.0)) {
    if (error != nullptr) *error = QStringLiteral("cannot write %1").arg(path);
    return false;
  }
  return true;
}

}  // namespace hybridarm::ui
