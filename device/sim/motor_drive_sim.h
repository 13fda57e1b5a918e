#pragma once
/// The motor drive's torque loop: the command, limited to the smaller of the profile's peak torque
/// and the gearhead-limited torque 7 / (10 eta), reaches the motor through a first-order lag with
/// the configured bandwidth. Held constant over a control period (zero-order hold), the lag is
/// integrated exactly at the integrator's stage times. Disabled: torque 0 at once (power stage
/// off). Units: N m at the motor axis. The constructor allocates (stage table); beginPeriod(),
/// torqueAtStageNm() and endPeriod() are real-time safe, noexcept and allocation-free.

#include <cstddef>
#include <vector>

#include "core/model/drive_train.h"
#include "core/plant/plant.h"

namespace hybridarm::device {

class MotorDriveSim {
 public:
  MotorDriveSim() = default;
  /// `stage_count` stage times i * period / (stage_count - 1), i = 0 .. stage_count - 1.
  MotorDriveSim(const core::DriveTrainParams& drive, double bandwidth_hz, double period_s,
                std::size_t stage_count);

  void beginPeriod(bool enable, double command_nm) noexcept;
  /// Torque at stage time i of the current period [N m].
  [[nodiscard]] double torqueAtStageNm(std::size_t i) const noexcept {
    return target_nm_ + (start_nm_ - target_nm_) * decay_[i];
  }
  void endPeriod() noexcept { torque_nm_ = torqueAtStageNm(decay_.size() - 1); }
  void reset() noexcept {
    torque_nm_ = start_nm_ = target_nm_ = 0.0;
    enabled_ = false;
  }

  [[nodiscard]] double torqueNm() const noexcept { return torque_nm_; }
  [[nodiscard]] double limitNm() const noexcept { return limit_nm_; }
  [[nodiscard]] core::DriveState state() const noexcept {
    return enabled_ ? core::DriveState::kEnabled : core::DriveState::kDisabled;
  }

 private:
  double limit_nm_ = 0.0;
  std::vector<double> decay_{1.0};  // exp(-t_i / tau) at the stage times
  double torque_nm_ = 0.0;
  double start_nm_ = 0.0;
  double target_nm_ = 0.0;
  bool enabled_ = false;
};

}  // namespace hybridarm::device
