#pragma once
/// One control cycle as it leaves the real-time thread: what the plant reported, what was
/// commanded, what the handler computed and how the cycle went in time. Consumers (GUI, recorder,
/// headless runs) receive it through their own SpscRing.
/// Units: SI (rad, N m) as in core/plant/plant.h, times in ns. Trivially copyable, fixed size,
/// no pointers; no throw.

#include <array>
#include <cstdint>
#include <type_traits>

#include "core/plant/plant.h"
#include "core/rt/supervisor_codes.h"

namespace hybridarm::core {

/// Named per-joint quantities a handler reports for telemetry. The symbols are the paper's; a
/// handler that does not compute a quantity leaves it 0 (the passive handler leaves all of them 0).
struct JointControllerOutputs {
  double target_q_rad = 0.0;    ///< reference angle the controller tracks
  double qr_nm = 0.0;           ///< Qr (9), resistance torque the controller models
  double qp_nm = 0.0;           ///< Qp (3) on the measured pressures
  double qe_nm = 0.0;           ///< Qe (5)/(15), torque asked of the electric drive at the joint
  double qm_nm = 0.0;           ///< Qm (16), the same at the motor axis
  double qh_estimate_nm = 0.0;  ///< the controller's estimate of the patient's torque Qh (14)
  double qd_nm = 0.0;           ///< Qd of (4): the torque commanded toward the target (impedance)
  std::uint32_t phase = 0;      ///< handler-defined (the controller's phase); 0 when idle
};

struct ControllerOutputs {
  std::array<JointControllerOutputs, kMaxJoints> joints{};
  /// The supervisor's state; kDisabled for a handler without one (passive: the drives are off).
  SupervisorState supervisor_state = SupervisorState::kDisabled;
  FaultCode fault = FaultCode::kNone;  ///< the latched fault; kNone for none
  std::uint32_t active_limits =
      0;  ///< bits of SafetyLimit (supervisor_status.h) that acted this cycle
};

struct TelemetrySample {
  std::uint64_t cycle = 0;             ///< cycle index since the loop started, contiguous
  std::int64_t loop_time_ns = 0;       ///< the deadline this cycle was released for, loop clock
  std::int64_t plant_time_ns = 0;      ///< sensors.timestamp_ns, the plant's clock
  std::int64_t wake_latency_ns = 0;    ///< actual wake minus deadline; 0 on the simulated clock
  std::int64_t compute_ns = 0;         ///< wake to the end of Plant::write()
  std::uint32_t missed_deadlines = 0;  ///< deadlines skipped after this cycle (overrun only)
  bool overrun = false;                ///< this cycle ended after the next deadline
  bool emergency_stop = false;         ///< the e-stop flag as this cycle read it, first
  ExchangeStatus read_status = ExchangeStatus::kOk;
  ExchangeStatus write_status = ExchangeStatus::kOk;
  SensorFrame sensors;
  CommandFrame command;
  ControllerOutputs outputs;
};

static_assert(std::is_trivially_copyable_v<TelemetrySample>);
static_assert(std::is_standard_layout_v<TelemetrySample>);

}  // namespace hybridarm::core
