#pragma once
/// The interaction-torque reflex (docs/safety.md "The interaction-torque reflex"; libfranka's
/// collision reflex is the model): while the device drives the joint toward a target, the
/// controller's estimate of the patient's torque Qh, low-pass filtered, and the torque the
/// controller commands toward the target (the impedance term Qd of (4)) are compared with the
/// limits. Above yield_nm the device yields, once, until a resume: the controller stops pushing
/// (stiffness to zero, transparent). Above stop_nm, or still above yield_nm persist_s after the
/// yield, the supervisor stops the device safely. Units N m at the joint, s. Real-time safe:
/// noexcept, allocation-free; one owner thread; no throw.

#include <cstdint>

#include "core/safety/safety_limits.h"

namespace hybridarm::core {

/// What the controller reported this cycle.
struct InteractionSample {
  double qh_estimate_nm = 0.0;  ///< the controller's estimate of Qh
  double push_nm = 0.0;         ///< the torque it commands toward the target
  bool tracking = false;        ///< it drives toward a target (robot, assist, a stiffness)
  /// The estimate comes from a fresh, on-time frame. After one that is not, the filter holds and
  /// nothing is judged for kSettleCycles: the observer's derivatives jump when frames resume.
  bool valid = false;
  /// A virtual wall acted last cycle: the range protection's own torque on the patient, bounded
  /// by its stiffness and the joint torque limit. Those cycles are not judged (the filter runs),
  /// as patient in charge, whose motion meets the walls too, is not.
  bool wall_acting = false;
};

/// This cycle's verdict.
struct InteractionAssessment {
  bool yield_now = false;    ///< the yield began this cycle
  bool stop = false;         ///< a safe stop is needed (FaultCode::kInteractionTorque)
  double filtered_nm = 0.0;  ///< the filtered estimate of Qh
};

class InteractionMonitor {
 public:
  InteractionMonitor(const InteractionLimits& limits, double period_s) noexcept;

  /// Cycles without judgement after an invalid sample: 10 ms at 1 kHz, twice the settling time
  /// of the 100 Hz observer's triple pole (docs/control.md).
  static constexpr std::uint32_t kSettleCycles = 10;

  /// One cycle; `running`: the supervisor is Running. Outside tracking nothing is judged and the
  /// filter follows the estimate.
  InteractionAssessment assess(const InteractionSample& sample, bool running) noexcept;
  /// The therapist resumes: the yield ends (the controller re-engages from where the arm is).
  void release() noexcept;
  [[nodiscard]] bool yielding() const noexcept { return yielding_; }
  /// The largest |filtered Qh| and |push| of the cycle the yield began [N m].
  [[nodiscard]] double yieldTorqueNm() const noexcept { return yield_torque_nm_; }

 private:
  void judge(const InteractionSample& sample, InteractionAssessment& a) noexcept;

  InteractionLimits limits_;
  double alpha_;
  std::uint64_t persist_cycles_;
  double filtered_nm_ = 0.0;
  bool yielding_ = false;
  std::uint64_t above_cycles_ = 0;
  std::uint32_t settle_left_ = 0;  // cycles still to skip after an invalid sample  // consecutive
                                   // cycles above yield_nm while yielding
  double yield_torque_nm_ = 0.0;
};

}  // namespace hybridarm::core
