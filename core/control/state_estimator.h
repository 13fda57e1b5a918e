#pragma once
/// Joint velocity and acceleration from the sampled angle: a constant-acceleration observer (the
/// alpha-beta-gamma filter) with its three poles placed together at exp(-w_o T).
/// It tracks a ramp and a parabola without steady-state error (zero delay for them); a motion with
/// jerk j lags by an error of order j / w_o^3 in position. docs/control.md gives the noise figures.
/// Units: rad, rad/s, rad/s^2, s. Real-time safe: no allocation, no throw after construction.

namespace hybridarm::core {

struct EstimatorParams {
  /// w_o / (2 pi): higher follows faster, passes more noise. 100 Hz: the patient-in-charge
  /// acceptance run's optimum (docs/control.md, "Estimator").
  double bandwidth_hz = 100.0;
};

struct JointEstimate {
  double q_rad = 0.0;
  double qd_rad_s = 0.0;
  double qdd_rad_s2 = 0.0;
};

class JointStateEstimator {
 public:
  /// Throws std::invalid_argument for a non-positive period or bandwidth.
  JointStateEstimator(const EstimatorParams& params, double period_s);

  /// Starts from a measured angle at rest (no transient on enable).
  void reset(double q_rad) noexcept;
  /// One sample of the angle sensor; returns the updated estimate.
  const JointEstimate& update(double q_measured_rad) noexcept;
  [[nodiscard]] const JointEstimate& estimate() const noexcept { return x_; }
  /// A period without a sample (a missed read): the prediction alone, so that the next sample's
  /// innovation spans one period, not two (else a single miss reads as a spike of acceleration:
  /// 80 N m in the model's Qh on the emulated CAN bus, #16).
  void coast() noexcept;

  /// Observer gains (k1, k2, k3) for the triple pole p = exp(-w_o T):
  /// k1 = 1 - p^3, k2 = 1.5 (1 - p)^2 (1 + p), k3 = (1 - p)^3 (docs/control.md derives them).
  [[nodiscard]] double k1() const noexcept { return k1_; }
  [[nodiscard]] double k2() const noexcept { return k2_; }
  [[nodiscard]] double k3() const noexcept { return k3_; }

 private:
  double period_s_;
  double k1_;
  double k2_;
  double k3_;
  JointEstimate x_;
};

}  // namespace hybridarm::core
