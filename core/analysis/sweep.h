#pragma once
/// Parameter studies around the paper's runs: vary one parameter of the 4.1 or 4.2 run and report
/// the peak torques against the device's limits. Not real-time; deterministic.

#include <optional>
#include <string_view>
#include <vector>

#include "core/analysis/reproduction.h"

namespace hybridarm::core {

enum class SweepParam { kGearRatio, kPa, kPb, kQm, kQ0, kOmegaMax };

/// "n", "pa", "pb", "qm", "q0", "omega_max" -> the parameter; anything else -> nullopt.
std::optional<SweepParam> parseSweepParam(std::string_view name);
std::string_view sweepParamName(SweepParam p);
/// The unit the CLI and reports use for the parameter ("", "kPa", "deg", "rad/s").
std::string_view sweepParamDisplayUnit(SweepParam p);
/// Display unit -> SI (deg -> rad), identity for the others.
double sweepParamToSi(SweepParam p, double display_value);

struct SweepRequest {
  SweepParam param = SweepParam::kGearRatio;
  double from_si = 0.0;  ///< in SI (rad for angles, kPa for pressures)
  double to_si = 0.0;
  int steps = 2;  ///< number of values, from and to included
  TherapyMode mode = TherapyMode::kPatientInCharge;
  double sample_rate_hz = 1000.0;
};

struct SweepRow {
  double value_si = 0.0;
  double peak_qh_nm = 0.0;           ///< max |Qh| (14): interaction with passive drives
  double peak_qe_nm = 0.0;           ///< max |Qe| (15): electric command at the joint
  double peak_qm_nm = 0.0;           ///< max |Qm| (16): at the motor axis
  double peak_gearhead_nm = 0.0;     ///< max |Qm| x gearhead ratio x eta at the gearhead output
  bool motor_nominal_holds = false;  ///< peak Qm <= motor nominal torque
  bool gearhead_holds = false;       ///< peak gearhead output <= its maximum (7 N m)
  bool interaction_holds = false;    ///< peak Qh <= 1.6 N m (the paper's interaction target)
};

inline constexpr double kInteractionTargetNm = 1.6;

/// Validates the request against the parameter's physical range and the profile, then runs one
/// simulation per value. Throws std::invalid_argument with a message naming the problem.
std::vector<SweepRow> runSweep(const JointProfile& joint, double gravity_m_s2,
                               const SweepRequest& request);

}  // namespace hybridarm::core
