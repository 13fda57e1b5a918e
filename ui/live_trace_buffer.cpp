#include "ui/live_trace_buffer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/model/units.h"

namespace hybridarm::ui {

LiveTraceBuffer::LiveTraceBuffer(std::size_t capacity, std::size_t joint)
    : capacity_(capacity), joint_(joint) {
  if (capacity == 0) throw std::invalid_argument("LiveTraceBuffer: capacity must be at least 1");
  if (joint >= core::kMaxJoints) throw std::invalid_argument("LiveTraceBuffer: no such joint");
  time_s_.resize(capacity);
  for (auto& v : values_) v.resize(capacity);
}

void LiveTraceBuffer::clear() noexcept {
  head_ = 0;
  size_ = 0;
  appended_ = 0;
  truth_known_ = false;
}

double LiveTraceBuffer::newestTime() const noexcept {
  return size_ == 0 ? 0.0 : time_s_[physical(size_ - 1)];
}

double LiveTraceBuffer::oldestTime() const noexcept { return size_ == 0 ? 0.0 : time_s_[head_]; }

void LiveTraceBuffer::append(std::span<const core::TelemetrySample> samples) noexcept {
  for (const core::TelemetrySample& s : samples) {
    const double t = static_cast<double>(s.loop_time_ns) * 1.0e-9;
    if (size_ > 0 && t < newestTime()) clear();
    std::size_t slot = 0;
    if (size_ < capacity_) {
      slot = physical(size_);
      ++size_;
    } else {
      slot = head_;
      head_ = (head_ + 1) % capacity_;
    }
    const core::JointSensors& sensors = s.sensors.joints[joint_];
    const core::JointControllerOutputs& o = s.outputs.joints[joint_];
    truth_known_ = s.sensors.truth_valid;
    const double qh =
        truth_known_ ? s.sensors.truth[joint_].interaction_torque_nm : o.qh_estimate_nm;
    time_s_[slot] = t;
    const auto put = [&](Trace trace, double v) {
      values_[static_cast<std::size_t>(trace)][slot] = v;
    };
    put(Trace::kAngle, core::radToDeg(sensors.q_rad));
    put(Trace::kTargetAngle, core::radToDeg(o.target_q_rad));
    put(Trace::kQr, o.qr_nm);
    put(Trace::kQp, o.qp_nm);
    put(Trace::kQe, o.qe_nm);
    put(Trace::kQh, qh);
    put(Trace::kQhEstimate, o.qh_estimate_nm);
    put(Trace::kQm, o.qm_nm);
    put(Trace::kMotorMeasured, sensors.motor_torque_actual_nm);
    put(Trace::kPa, sensors.pa_kpa);
    put(Trace::kPb, sensors.pb_kpa);
    ++appended_;
  }
}

std::size_t LiveTraceBuffer::lowerBound(double t_s) const noexcept {
  std::size_t lo = 0;
  std::size_t hi = size_;
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (time_s_[physical(mid)] < t_s) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  return lo;
}

void LiveTraceBuffer::columnsFor(double from_s, double to_s, std::size_t columns,
                                 Columns& out) const {
  out.from_s = from_s;
  out.width_s = columns > 0 && to_s > from_s ? (to_s - from_s) / static_cast<double>(columns) : 0.0;
  out.bounds.resize(columns + 1);
  if (columns == 0) return;
  out.bounds[0] = lowerBound(from_s);
  for (std::size_t c = 1; c < columns; ++c)
    out.bounds[c] = lowerBound(from_s + static_cast<double>(c) * out.width_s);
  out.bounds[columns] = lowerBound(std::nextafter(to_s, std::numeric_limits<double>::infinity()));
}

LiveTraceBuffer::Range LiveTraceBuffer::decimate(Trace trace, double from_s, double to_s,
                                                 std::size_t columns,
                                                 std::vector<PlotPoint>& out) const {
  Columns c;
  columnsFor(from_s, to_s, columns, c);
  return decimate(trace, c, out);
}

LiveTraceBuffer::Range LiveTraceBuffer::decimate(Trace trace, const Columns& columns,
                                                 std::vector<PlotPoint>& out) const {
  out.clear();
  Range range{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  if (size_ == 0 || columns.bounds.size() < 2 || !(columns.width_s > 0.0)) return range;
  const double* v = values_[static_cast<std::size_t>(trace)].data();
  // Each column is a contiguous run of logical indices, and each run at most two contiguous
  // physical runs of the ring: the inner loop is a plain scan of doubles, no modulo and no
  // division per sample.
  for (std::size_t c = 0; c + 1 < columns.bounds.size(); ++c) {
    const std::size_t begin = columns.bounds[c];
    const std::size_t end = columns.bounds[c + 1];
    if (end <= begin) continue;
    double lo = std::numeric_limits<double>::infinity();
    double hi = -std::numeric_limits<double>::infinity();
    std::size_t lo_at = 0;
    std::size_t hi_at = 0;
    const auto scan = [&](std::size_t p0, std::size_t p1, std::size_t logical0) {
      for (std::size_t p = p0; p < p1; ++p) {
        const double x = v[p];  // NaN fails both comparisons and is skipped
        if (x < lo) {
          lo = x;
          lo_at = logical0 + (p - p0);
        }
        if (x > hi) {
          hi = x;
          hi_at = logical0 + (p - p0);
        }
      }
    };
    const std::size_t p_begin = physical(begin);
    const std::size_t count = end - begin;
    const std::size_t first_run = std::min(count, capacity_ - p_begin);
    scan(p_begin, p_begin + first_run, begin);
    if (first_run < count) scan(0, count - first_run, begin + first_run);
    if (!std::isfinite(lo) || !std::isfinite(hi)) continue;
    const double t = columns.from_s + (static_cast<double>(c) + 0.5) * columns.width_s;
    if (lo_at <= hi_at) {
      out.push_back({t, lo});
      out.push_back({t, hi});
    } else {
      out.push_back({t, hi});
      out.push_back({t, lo});
    }
    range.lo = std::min(range.lo, lo);
    range.hi = std::max(range.hi, hi);
  }
  return range;
}

}  // namespace hybridarm::ui
