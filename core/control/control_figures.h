#pragma once
/// The figures of a controlled run, accumulated from telemetry samples: interaction torque Qh,
/// tracking error, motor torque and the pneumatic drive's share. The same numbers are printed by
/// `hybridarm-cli run` and asserted by the acceptance tests. Units: N m, rad. Not real-time (the
/// consumer side); add() allocates nothing.

#include <cstddef>
#include <cstdint>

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
  /// <Qp, Q> / <Q, Q> over the driven samples, Q = Qp + Qe: the share of the joint torque's mean
  /// square the pneumatic drive carries; with the electric share it sums to 1 (either may be
  /// negative when the drives oppose each other).
  double pneumatic_share = 0.0;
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

 private:
  std::size_t joint_;
  double free_min_rad_;
  double free_max_rad_;
  ControlFigures f_;
  double sum_qh2_ = 0.0;
  double sum_qh2_free_ = 0.0;
  double sum_err2_ = 0.0;
  double sum_qm2_ = 0.0;
  double sum_qp2_ = 0.0;
  double sum_qe2_ = 0.0;
  double sum_qp_q_ = 0.0;
  double sum_q2_ = 0.0;
};

}  // namespace hybridarm::core
