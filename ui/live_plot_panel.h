#pragma once
/// The live plots of a session: joint angle (measured and target), the joint torques Qr, Qp, Qe
/// and Qh, the motor torque Qm with its continuous and peak limits, and the bundle pressures, on
/// a shared scrolling time axis (5-30 s). Telemetry is appended in batches; a frame timer
/// (40 Hz) decimates min/max per pixel column and replots only when something changed, so the
/// cost per frame does not depend on the sample rate. Pause freezes the view (data keeps
/// arriving), autoscale follows the data, a click on a legend entry hides or shows its trace.
/// Units on every axis: s, deg, N m, kPa. GUI thread only.

#include <QElapsedTimer>
#include <QTimer>
#include <QWidget>

#include <array>
#include <span>
#include <vector>

#include "core/rt/telemetry_sample.h"
#include "ui/live_trace_buffer.h"

class QCheckBox;
class QCPAbstractLegendItem;
class QCPAxisRect;
class QCPGraph;
class QCPItemText;
class QCustomPlot;
class QLabel;
class QSpinBox;
class QToolButton;

namespace hybridarm::ui {

/// Limits drawn on the plots and the fixed scales used without autoscale.
struct LivePlotLimits {
  double motor_nominal_nm = 0.434;  ///< continuous torque at the motor axis
  double motor_peak_nm = 0.868;     ///< peak torque at the motor axis
  double angle_min_deg = 180.0;     ///< the joint's range
  double angle_max_deg = 290.0;
  double pressure_max_kpa = 600.0;
};

class LivePlotPanel : public QWidget {
  Q_OBJECT

 public:
  static constexpr int kFrameIntervalMs = 25;
  static constexpr double kMinWindowS = 5.0;
  static constexpr double kMaxWindowS = 30.0;

  explicit LivePlotPanel(const LivePlotLimits& limits, QWidget* parent = nullptr);

  void setLimits(const LivePlotLimits& limits);
  /// Appends a batch (oldest first) and asks for a frame.
  void append(std::span<const core::TelemetrySample> samples);
  void clear();

  void setWindowSeconds(double seconds);
  [[nodiscard]] double windowSeconds() const noexcept { return window_s_; }
  void setPaused(bool paused);
  [[nodiscard]] bool paused() const noexcept { return paused_; }
  void setAutoscale(bool on);
  [[nodiscard]] bool autoscale() const noexcept { return autoscale_; }
  void setTraceVisible(Trace trace, bool visible);
  [[nodiscard]] bool traceVisible(Trace trace) const;

  /// Decimates and replots now; returns the frame's duration [ms] (benchmarks, tests).
  double renderFrame();
  [[nodiscard]] const LiveTraceBuffer& buffer() const noexcept { return buffer_; }
  /// Points the trace's graph holds after the last frame.
  [[nodiscard]] int pointCount(Trace trace) const;
  /// Frames rendered in the last full second.
  [[nodiscard]] double framesPerSecond() const noexcept { return fps_; }
  [[nodiscard]] QCustomPlot* plot() const noexcept { return plot_; }

 signals:
  void pausedChanged(bool paused);

 protected:
  void changeEvent(QEvent* event) override;

 private:
  void buildPlot();
  void addTrace(Trace trace, int rect, const QString& name, int colour, bool dashed);
  void addLimitLines();
  void restyle();
  void onFrameTimer();
  void updateRanges(double from_s, double to_s);
  void onLegendClick(QCPAbstractLegendItem* item);
  void updateQhName();

  LivePlotLimits limits_;
  LiveTraceBuffer buffer_;
  QCustomPlot* plot_ = nullptr;
  std::array<QCPAxisRect*, 4> rects_{};
  std::array<QCPGraph*, kTraceCount> graphs_{};
  std::array<int, kTraceCount> rect_of_{};
  std::vector<QCPItemText*> limit_labels_;
  QSpinBox* window_box_ = nullptr;
  QToolButton* pause_button_ = nullptr;
  QCheckBox* autoscale_box_ = nullptr;
  QLabel* hint_ = nullptr;
  QTimer frame_timer_;
  std::vector<PlotPoint> scratch_;
  LiveTraceBuffer::Columns columns_;
  double window_s_ = 10.0;
  bool paused_ = false;
  bool autoscale_ = true;
  bool dirty_ = false;
  bool truth_label_ = true;
  QElapsedTimer fps_clock_;
  int frames_ = 0;
  double fps_ = 0.0;
};

}  // namespace hybridarm::ui
