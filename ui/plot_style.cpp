#include "ui/plot_style.h"

#include <qcustomplot.h>

#include <QApplication>
#include <QStyleFactory>

#include <array>

namespace hybridarm::ui {
namespace {

// Okabe-Ito without its black and yellow (too faint on white); the dark variants are lighter.
constexpr std::array<QRgb, 7> kLight{0xff0072b2, 0xffd55e00, 0xff009e73, 0xffcc79a7,
                                     0xffe69f00, 0xff56b4e9, 0xff7f7f7f};
constexpr std::array<QRgb, 7> kDark{0xff5aa9e6, 0xffff8c42, 0xff3cc79a, 0xffe9a0c9,
                                    0xfff0c05a, 0xff9ad7f5, 0xffb0b0b0};

QPalette darkPalette() {
  QPalette p;
  p.setColor(QPalette::Window, QColor(0x26, 0x29, 0x2e));
  p.setColor(QPalette::WindowText, QColor(0xe4, 0xe6, 0xea));
  p.setColor(QPalette::Base, QColor(0x1d, 0x1f, 0x23));
  p.setColor(QPalette::AlternateBase, QColor(0x2b, 0x2e, 0x33));
  p.setColor(QPalette::Text, QColor(0xe4, 0xe6, 0xea));
  p.setColor(QPalette::Button, QColor(0x33, 0x37, 0x3d));
  p.setColor(QPalette::ButtonText, QColor(0xe4, 0xe6, 0xea));
  p.setColor(QPalette::Highlight, QColor(0x3d, 0x7e, 0xc4));
  p.setColor(QPalette::HighlightedText, Qt::white);
  p.setColor(QPalette::ToolTipBase, QColor(0x33, 0x37, 0x3d));
  p.setColor(QPalette::ToolTipText, QColor(0xe4, 0xe6, 0xea));
  p.setColor(QPalette::PlaceholderText, QColor(0x8a, 0x90, 0x98));
  p.setColor(QPalette::Disabled, QPalette::Text, QColor(0x7a, 0x7f, 0x86));
  p.setColor(QPalette::Disabled, QPalette::ButtonText, QColor(0x7a, 0x7f, 0x86));
  p.setColor(QPalette::Disabled, QPalette::WindowText, QColor(0x7a, 0x7f, 0x86));
  return p;
}

void styleAxis(QCPAxis* axis, const QColor& text, const QColor& grid, const QColor& sub) {
  axis->setBasePen(QPen(text.darker(110), 1));
  axis->setTickPen(QPen(text, 1));
  axis->setSubTickPen(QPen(text, 1));
  axis->setTickLabelColor(text);
  axis->setLabelColor(text);
  axis->grid()->setPen(QPen(grid, 1, Qt::SolidLine));
  axis->grid()->setSubGridPen(QPen(sub, 1, Qt::DotLine));
  axis->grid()->setZeroLinePen(QPen(grid.darker(130), 1));
}

}  // namespace

QPalette lightPalette() {
  QPalette p;
  p.setColor(QPalette::Window, QColor(0xf4, 0xf5, 0xf7));
  p.setColor(QPalette::WindowText, QColor(0x20, 0x24, 0x2a));
  p.setColor(QPalette::Base, QColor(0xff, 0xff, 0xff));
  p.setColor(QPalette::AlternateBase, QColor(0xee, 0xf0, 0xf3));
  p.setColor(QPalette::Text, QColor(0x20, 0x24, 0x2a));
  p.setColor(QPalette::Button, QColor(0xe8, 0xea, 0xee));
  p.setColor(QPalette::ButtonText, QColor(0x20, 0x24, 0x2a));
  p.setColor(QPalette::Highlight, QColor(0x2f, 0x6f, 0xb3));
  p.setColor(QPalette::HighlightedText, Qt::white);
  p.setColor(QPalette::ToolTipBase, QColor(0xff, 0xff, 0xf0));
  p.setColor(QPalette::ToolTipText, QColor(0x20, 0x24, 0x2a));
  p.setColor(QPalette::PlaceholderText, QColor(0x80, 0x86, 0x8e));
  p.setColor(QPalette::Disabled, QPalette::Text, QColor(0x9a, 0x9f, 0xa6));
  p.setColor(QPalette::Disabled, QPalette::ButtonText, QColor(0x9a, 0x9f, 0xa6));
  p.setColor(QPalette::Disabled, QPalette::WindowText, QColor(0x9a, 0x9f, 0xa6));
  return p;
}

Theme parseTheme(const QString& text) {
  if (text == QLatin1String("light")) return Theme::kLight;
  if (text == QLatin1String("dark")) return Theme::kDark;
  return Theme::kSystem;
}

QString themeName(Theme theme) {
  switch (theme) {
    case Theme::kLight:
      return QStringLiteral("light");
    case Theme::kDark:
      return QStringLiteral("dark");
    case Theme::kSystem:
      break;
  }
  return QStringLiteral("system");
}

void applyTheme(QApplication& app, Theme theme) {
  if (theme == Theme::kSystem) return;
  QApplication::setStyle(QStyleFactory::create(QStringLiteral("Fusion")));
  QApplication::setPalette(theme == Theme::kDark ? darkPalette() : lightPalette());
  static_cast<void>(app);
}

bool isDark(const QPalette& palette) { return palette.color(QPalette::Window).lightness() < 110; }

QColor traceColour(int index, const QPalette& palette) {
  const auto& table = isDark(palette) ? kDark : kLight;
  return QColor::fromRgb(table[static_cast<std::size_t>(index) % table.size()]);
}

QColor limitColour(const QPalette& palette, bool peak) {
  if (peak) return isDark(palette) ? QColor(0xff, 0x6b, 0x6b) : QColor(0xc0, 0x39, 0x2b);
  return isDark(palette) ? QColor(0xf0, 0xc0, 0x5a) : QColor(0xb9, 0x77, 0x0e);
}

void styleAxisRect(QCPAxisRect& rect, const QPalette& palette) {
  const QColor text = palette.color(QPalette::Text);
  const QColor base = palette.color(QPalette::Base);
  const QColor grid = isDark(palette) ? base.lighter(170) : base.darker(112);
  const QColor sub = isDark(palette) ? base.lighter(130) : base.darker(105);
  for (QCPAxis* axis : rect.axes()) styleAxis(axis, text, grid, sub);
  rect.setBackground(QBrush(base));
}

void stylePlot(QCustomPlot& plot, const QPalette& palette) {
  plot.setBackground(QBrush(palette.color(QPalette::Window)));
  for (QCPAxisRect* rect : plot.axisRects()) styleAxisRect(*rect, palette);
  const QColor text = palette.color(QPalette::Text);
  QColor legend_bg = palette.color(QPalette::Base);
  legend_bg.setAlpha(215);
  const auto style_legend = [&](QCPLegend* legend) {
    legend->setBrush(QBrush(legend_bg));
    legend->setBorderPen(QPen(palette.color(QPalette::Mid), 1));
    legend->setTextColor(text);
    legend->setSelectedTextColor(text);
  };
  if (plot.legend != nullptr) style_legend(plot.legend);
  for (int i = 0; i < plot.layerCount(); ++i) {
    for (QCPLayerable* l : plot.layer(i)->children()) {
      if (auto* legend = qobject_cast<QCPLegend*>(l)) style_legend(legend);
    }
  }
}

}  // namespace hybridarm::ui
