#pragma once
/// The summary figures of a session, each with one definition (docs/control.md "Summary
/// figures"): what `hybridarm-cli run` prints from its telemetry, and what `sessions show` and the
/// review print from the record (core/store/session_figures.h). Range of motion, interaction
/// torque Qh and motor torque over every sample; the drives' torques and the pneumatic share over
/// the driven samples (drive enabled, supervisor Running). A value that is not finite is left out
/// of its figure. Units: rad, N m; the share is a fraction. add() allocates nothing.

#include <cstdint>
#include <string>

namespace hybridarm::core {

/// One cycle as the summary figures see it.
struct SummarySample {
  double q_rad = 0.0;
  double qh_nm = 0.0;  ///< the simulation's truth where it is valid, else the estimate
  bool qh_from_truth = false;
  double motor_torque_nm = 0.0;  ///< commanded to the motor, as the supervisor limited it
  double qp_nm = 0.0;            ///< Qp (3) on the measured pressures
  double qe_nm = 0.0;            ///< Qe (5)/(15), asked of the electric drive at the joint
  bool driven = false;           ///< the drive enabled and the supervisor Running
};

struct SummaryFigures {
  std::uint64_t samples = 0;
  std::uint64_t driven_samples = 0;
  bool qh_from_truth = true;  ///< every sample's Qh was the simulation's truth
  double q_min_rad = 0.0;     ///< range of motion reached
  double q_max_rad = 0.0;
  double peak_qh_nm = 0.0;  ///< max |Qh|
  double rms_qh_nm = 0.0;
  double peak_motor_torque_nm = 0.0;  ///< max |Qm| commanded
  double rms_motor_torque_nm = 0.0;
  double rms_qp_nm = 0.0;  ///< over the driven samples
  double rms_qe_nm = 0.0;
  /// <Qp, Q> / <Q, Q> over the driven samples, Q = Qp + Qe: the share of the joint torque's mean
  /// square the pneumatic drive carries; with the electric share it sums to 1 (either may leave
  /// 0..1 when the drives oppose each other). 0 when nothing was driven.
  double pneumatic_share = 0.0;
  /// How much of the motion the device drove: W_dev / (W_dev + W_h), with W_dev = sum |Q dq| the
  /// work of the joint torque Q = Qp + Qe on the driven samples (0 on the others) and W_h =
  /// sum |Qh dq| the patient's, dq the angle's step from the sample before (docs/control.md).
  /// 1: the device moved a passive arm; 0: the patient moved a device that did no work. 0 when
  /// the joint did not move.
  double device_work_share = 0.0;
  double device_work_j = 0.0;   ///< W_dev
  double patient_work_j = 0.0;  ///< W_h
};

/// The summary figures in words, one line each: the one wording of `hybridarm-cli run` (from its
/// telemetry) and of `sessions show`, the review and the report (from the record).
struct SummaryFigureText {
  std::string range;         ///< "range reached: ... deg"
  std::string interaction;   ///< "interaction torque Qh (simulated|estimated): peak ..., RMS ..."
  std::string joint_torque;  ///< the drives' RMS torques and the pneumatic share; "" if not driven
  std::string work_share;    ///< "device's share of the work: ..."
  std::string motor_torque;  ///< "motor torque Qm: peak ..., RMS ..."
};

[[nodiscard]] SummaryFigureText summaryFigureText(const SummaryFigures& f);

class SummaryFiguresAccumulator {
 public:
  void add(const SummarySample& s) noexcept;
  [[nodiscard]] SummaryFigures figures() const noexcept;

 private:
  void addWork(const SummarySample& s, double dq_rad) noexcept;

  SummaryFigures f_;
  bool any_q_ = false;
  double last_q_rad_ = 0.0;  // the last finite angle, for the works' dq
  std::uint64_t n_qh_ = 0;
  std::uint64_t n_qm_ = 0;
  std::uint64_t n_drive_ = 0;
  double sum_qh2_ = 0.0;
  double sum_qm2_ = 0.0;
  double sum_qp2_ = 0.0;
  double sum_qe2_ = 0.0;
  double sum_qp_q_ = 0.0;
  double sum_q2_ = 0.0;
};

}  // namespace hybridarm::core
