#pragma once
/// The live plots' data: the last seconds of one joint's telemetry as time-ordered columns, and
/// min/max decimation per pixel column so a frame draws at most two points per column and trace
/// whatever the sample rate. No widgets: the plot panel, its test and its benchmark share it.
/// Units: time s (loop clock since the session's first cycle), angles deg, torques N m,
/// pressures kPa. Thread: GUI thread only. append() allocates nothing after construction; the
/// constructor throws std::invalid_argument for a capacity of 0.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/rt/telemetry_sample.h"

namespace hybridarm::ui {

/// The traces the live view draws.
enum class Trace : std::uint8_t {
  kAngle,          ///< q, measured [deg]
  kTargetAngle,    ///< the controller's target q [deg]
  kQr,             ///< Qr (9), the resistance the controller models [N m]
  kQp,             ///< Qp (3), pneumatic torque on the measured pressures [N m]
  kQe,             ///< Qe (5), electric drive's torque at the joint [N m]
  kQh,             ///< Qh, interaction: the simulation's truth when known, else the estimate [N m]
  kQhEstimate,     ///< the controller's estimate of Qh (14) [N m]
  kQm,             ///< Qm (16), motor torque command at the motor axis [N m]
  kMotorMeasured,  ///< the drive's torque actual value, motor axis [N m]
  kPa,             ///< bundle a pressure [kPa]
  kPb,             ///< bundle b pressure [kPa]
};
inline constexpr std::size_t kTraceCount = 11;

/// One decimated point: a pixel column's time and one extreme of the trace in it.
struct PlotPoint {
  double t_s = 0.0;
  double value = 0.0;
};

class LiveTraceBuffer {
 public:
  /// Keeps the newest `capacity` samples of `joint` (30 s at 1 kHz: 30'000).
  explicit LiveTraceBuffer(std::size_t capacity, std::size_t joint = 0);

  /// Appends samples, oldest first; a sample older than the newest kept restarts the buffer
  /// (a new session). Overwrites the oldest when full.
  void append(std::span<const core::TelemetrySample> samples) noexcept;
  void clear() noexcept;

  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  [[nodiscard]] std::size_t capacity() const noexcept { return capacity_; }
  [[nodiscard]] bool empty() const noexcept { return size_ == 0; }
  [[nodiscard]] double newestTime() const noexcept;
  [[nodiscard]] double oldestTime() const noexcept;
  /// Whether the last sample had the simulation's truth (Qh is then the true interaction).
  [[nodiscard]] bool truthKnown() const noexcept { return truth_known_; }
  /// Samples appended since construction or clear().
  [[nodiscard]] std::uint64_t appended() const noexcept { return appended_; }

  /// The pixel columns of a view: [from_s, to_s] split into equal columns, with the logical sample
  /// index where each begins (bounds[c] .. bounds[c + 1]). Shared by every trace of a frame.
  struct Columns {
    double from_s = 0.0;
    double width_s = 0.0;
    std::vector<std::size_t> bounds;  ///< columns + 1 entries
  };
  void columnsFor(double from_s, double to_s, std::size_t columns, Columns& out) const;

  /// The value range a decimation saw (lo > hi when nothing was).
  struct Range {
    double lo;
    double hi;
  };
  /// Min/max of `trace` per column into `out` (cleared first): per non-empty column two points at
  /// the column's centre, min then max in the order they occurred. Non-finite values are skipped.
  Range decimate(Trace trace, const Columns& columns, std::vector<PlotPoint>& out) const;
  /// The same for one trace, computing the columns.
  Range decimate(Trace trace, double from_s, double to_s, std::size_t columns,
                 std::vector<PlotPoint>& out) const;

 private:
  [[nodiscard]] std::size_t physical(std::size_t logical) const noexcept {
    return (head_ + logical) % capacity_;
  }
  /// First logical index whose time is >= t_s.
  [[nodiscard]] std::size_t lowerBound(double t_s) const noexcept;

  std::size_t capacity_;
  std::size_t joint_;
  std::vector<double> time_s_;
  std::array<std::vector<double>, kTraceCount> values_;
  std::size_t head_ = 0;  // physical index of the oldest sample
  std::size_t size_ = 0;
  std::uint64_t appended_ = 0;
  bool truth_known_ = false;
};

}  // namespace hybridarm::ui
