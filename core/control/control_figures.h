#pragma once
/// The figures of a controlled run, accumulated from telemetry samples: interaction torque Qh,
/// tracking error, motor torque and the pneumatic drive's share. The same numbers are printed by
/// `hybridarm-cli run` and asserted by the acceptance tests; the summary figures among them
/// (range, Qh, motor torque, the drives' torques and share) are SummaryFiguresAccumulator's, the
/// one definition the review and `sessions show` use too (#17). Units: N m, rad. Not real-time
/// (the consumer side); add() allocates nothing.

#include <cstddef>
#include <cstdint>

#include "core/analysis/summary_figures.h"
#include "core/rt/telemetry_sample.h"

namespace hybridarm::core {

struct ControlFigures {
  std::uint64_t samples = 0;
  std::uint64_t driven_samples = 0;     ///< samples in which the controller drove the joint
  std::uint64_t following_samples = 0;  ///< driven and on the trajectory (tracking is measured)
  bool qh_from_truth = true;            ///< Qh from the simulation's truth, else the estimate
  double peak_qh_nm = 0.0;              ///< max |Qh|
  double rms_qh_nm = 0.0;
  std::uint64_t free_samples = 0;  ///< samples inside the free range (no wall, no end stop)
  double peak_qh_free_nm = 0.0;    ///< max |Qh| inside the free range: the transparency figure
  double rms_qh_free_nm = 0.0;
  double peak_tracking_error_rad = 0.0;  ///< max |q - q_target| while following the trajectory
  double rms_tracking_error_rad = 0.0;
  double peak_motor_torque_nm = 0.0;  ///< max |Qm| commanded
  double rms_motor_torque_nm = 0.0;
  double rms_qp_nm = 0.0;  ///< Qp on the measurements while driven
  double rms_qe_nm = 0.0;
  double pneumatic_share = 0.0;  ///< SummaryFigures::pneumatic_share
  double q_min_rad = 0.0;
  double q_max_rad = 0.0;
};

class ControlFiguresAccumulator {
 public:
  /// A sample counts as driven when its command enables the drive and the supervisor is Running.
  /// The free range [free_min_rad, free_max_rad]: where neither a virtual wall nor an end stop
  /// acts, so Qh there measures the exoskeleton's impedance alone.
  explicit ControlFiguresAccumulator(std::size_t joint, double free_min_rad = -1e9,
                                     double free_max_rad = 1e9)
      : joint_(joint), free_min_rad_(free_min_rad), free_max_rad_(free_max_rad) {}

  void add(const TelemetrySample& s) noexcept;
  [[nodiscard]] ControlFigures figures() const noexcept;
  /// The summary figures of the same samples, as `sessions show` computes them from the record.
  [[nodiscard]] SummaryFigures summaryFigures() const noexcept { return summary_.figures(); }

  /// What the summary figures see of sample `s` at `joint` (< s.sensors.joint_count).
  [[nodiscard]] static SummarySample summarySample(const TelemetrySample& s,
                                                   std::size_t joint) noexcept;

 private:
  std::size_t joint_;
  double free_min_rad_;
  double free_max_rad_;
  ControlFigures f_;
  SummaryFiguresAccumulator summary_;
  double sum_qh2_free_ = 0.0;
  double sum_err2_ = 0.0;
};

}  // namespace hybridarm::core
