#pragma once
/// Draws a reproduction figure (core::Figure) on a QCustomPlot and renders it to PNG offscreen.
/// GUI thread only (QCustomPlot is a QWidget). Values are plotted as computed: N m over seconds.

#include <QString>

#include "core/analysis/reproduction.h"

class QCustomPlot;

namespace hybridarm::ui {

inline constexpr int kFigureWidthPx = 1200;  ///< size of the PNGs written by `reproduce`
inline constexpr int kFigureHeightPx = 700;

/// Replaces the plot's content with the figure: one graph per series (alternatives dashed),
/// reference lines, title, axis labels with units, legend.
void showFigure(QCustomPlot& plot, const core::Figure& figure);

/// Renders the figure into a PNG of exactly width x height pixels. Needs a QApplication (the
/// offscreen platform is enough). Returns false and sets *error when the file cannot be written.
bool renderFigurePng(const core::Figure& figure, const QString& path, int width, int height,
                     QString* error);

}  // namespace hybridarm::ui
