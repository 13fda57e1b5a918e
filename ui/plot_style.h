#pragma once
/// Looks shared by the live and the review plots: colours that read on dark and light themes
/// (Okabe-Ito, distinguishable with the common colour-vision deficiencies), axes and grids in the
/// palette's text colours, and the application's light and dark palettes. GUI thread only.

#include <QColor>
#include <QPalette>
#include <QString>

class QApplication;
class QCPAxisRect;
class QCustomPlot;

namespace hybridarm::ui {

enum class Theme { kSystem, kLight, kDark };

/// "system", "light", "dark"; unknown text gives kSystem.
[[nodiscard]] Theme parseTheme(const QString& text);
[[nodiscard]] QString themeName(Theme theme);
/// Fusion with a calm light or dark palette; kSystem leaves the platform's style alone.
void applyTheme(QApplication& app, Theme theme);
/// The calm light palette: what printed figures and reports are drawn in.
[[nodiscard]] QPalette lightPalette();
/// The palette's window is dark.
[[nodiscard]] bool isDark(const QPalette& palette);

/// The i-th trace colour, brightened on a dark background.
[[nodiscard]] QColor traceColour(int index, const QPalette& palette);
/// Colour of limit lines (motor continuous and peak torque).
[[nodiscard]] QColor limitColour(const QPalette& palette, bool peak);

/// Background, axes, ticks, grid and legend of the whole plot in the palette's colours.
void stylePlot(QCustomPlot& plot, const QPalette& palette);
/// Axes, ticks, labels and grid of one axis rect.
void styleAxisRect(QCPAxisRect& rect, const QPalette& palette);

}  // namespace hybridarm::ui
