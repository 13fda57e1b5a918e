#include "core/analysis/sweep.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "core/model/units.h"

namespace hybridarm::core {
namespace {

struct ParamInfo {
  SweepParam param;
  std::string_view name;
  std::string_view unit;
};

constexpr std::array<ParamInfo, 6> kParams{{
    {SweepParam::kGearRatio, "n", ""},
    {SweepParam::kPa, "pa", "kPa"},
    {SweepParam::kPb, "pb", "kPa"},
    {SweepParam::kQm, "qm", "deg"},
    {SweepParam::kQ0, "q0", "deg"},
    {SweepParam::kOmegaMax, "omega_max", "rad/s"},
}};

const ParamInfo& info(SweepParam p) {
  return *std::find_if(kParams.begin(), kParams.end(),
                       [p](const ParamInfo& i) { return i.param == p; });
}

/// Allowed interval of a parameter, in SI. Pressures up to the bundle's rating, amplitude such that
/// a muscle never contracts past Cmax over the motion: 2 r qm <= Cmax.
std::pair<double, double> allowedRange(const JointProfile& joint, SweepParam p) {
  const auto& pn = joint.params.pneumatics;
  switch (p) {
    case SweepParam::kGearRatio:
      return {1.0, 500.0};
    case SweepParam::kPa:
      return {0.0, pn.bundle_a.max_pressure_kpa};
    case SweepParam::kPb:
      return {0.0, pn.bundle_b.max_pressure_kpa};
    case SweepParam::kQm: {
      const double cmax = std::min(pn.bundle_a.max_contraction_m, pn.bundle_b.max_contraction_m);
      return {1e-6, std::min(degToRad(90.0), cmax / (2.0 * joint.params.geometry.pulley_radius_m))};
    }
    case SweepParam::kQ0:
      return {0.0, degToRad(360.0)};
    case SweepParam::kOmegaMax:
      return {1.0, 50.0};
  }
  return {0.0, 0.0};
}

double toDisplay(SweepParam p, double si) {
  return sweepParamDisplayUnit(p) == "deg" ? radToDeg(si) : si;
}

void apply(SimulationCase& run, SweepParam p, double v) {
  switch (p) {
    case SweepParam::kGearRatio:
      run.gear_ratio = v;
      break;
    case SweepParam::kPa:
      run.pa_kpa = v;
      break;
    case SweepParam::kPb:
      run.pb_kpa = v;
      break;
    case SweepParam::kQm:
      run.motion.qm_rad = v;
      break;
    case SweepParam::kQ0:
      run.motion.q0_rad = v;
      break;
    case SweepParam::kOmegaMax:
      run.motion.omega_end_rad_s = v;
      break;
  }
}

}  // namespace

std::optional<SweepParam> parseSweepParam(std::string_view name) {
  for (const auto& i : kParams) {
    if (i.name == name) return i.param;
  }
  return std::nullopt;
}

std::string_view sweepParamName(SweepParam p) { return info(p).name; }
std::string_view sweepParamDisplayUnit(SweepParam p) { return info(p).unit; }
double sweepParamToSi(SweepParam p, double display_value) {
  return sweepParamDisplayUnit(p) == "deg" ? degToRad(display_value) : display_value;
}

std::vector<SweepRow> runSweep(const JointProfile& joint, double gravity_m_s2,
                               const SweepRequest& req) {
  const std::string name(sweepParamName(req.param));
  const std::string unit(sweepParamDisplayUnit(req.param));
  if (!std::isfinite(req.from_si) || !std::isfinite(req.to_si)) {
    throw std::invalid_argument("--from and --to must be finite numbers");
  }
  if (req.from_si > req.to_si) throw std::invalid_argument("--from must not be greater than --to");
  if (req.steps < 2)
    throw std::invalid_argument("--steps must be at least 2, got " + std::to_string(req.steps));
  if (req.steps > 10000)
    throw std::invalid_argument("--steps must be at most 10000, got " + std::to_string(req.steps));
  const auto [lo, hi] = allowedRange(joint, req.param);
  if (req.from_si < lo || req.to_si > hi) {
    std::ostringstream msg;
    msg << name << " must lie in [" << toDisplay(req.param, lo) << ", " << toDisplay(req.param, hi)
        << "]" << (unit.empty() ? "" : " " + unit) << ", got [" << toDisplay(req.param, req.from_si)
        << ", " << toDisplay(req.param, req.to_si) << "]";
    throw std::invalid_argument(msg.str());
  }
  const auto& dt = joint.params.drive_train;
  std::vector<SweepRow> rows;
  rows.reserve(static_cast<std::size_t>(req.steps));
  for (int i = 0; i < req.steps; ++i) {
    const double v = req.from_si + (req.to_si - req.from_si) * i / (req.steps - 1);
    SimulationCase run = req.mode == TherapyMode::kPatientInCharge
                             ? paperPatientInChargeCase(joint, dt.gearRatio())
                             : paperRobotInChargeCase(joint);
    apply(run, req.param, v);
    const auto samples =
        simulateImposedMotion(joint.params, gravity_m_s2, run, 1.0 / req.sample_rate_hz);
    SweepRow row;
    row.value_si = v;
    for (const auto& s : samples) {
      // (14) and (15) are the same expression Qr - Qp: Qh names it as felt by the patient with
      // passive drives, Qe as the command the electric drive takes when active.
      row.peak_qh_nm = std::max(row.peak_qh_nm, std::abs(s.torques.net_nm));
      row.peak_qm_nm = std::max(row.peak_qm_nm, std::abs(s.torques.motor_nm));
    }
    row.peak_qe_nm = row.peak_qh_nm;
    row.peak_gearhead_nm = std::abs(gearheadOutputTorque(dt, row.peak_qm_nm));
    row.motor_nominal_holds = row.peak_qm_nm <= dt.motor_nominal_torque_nm;
    row.gearhead_holds = row.peak_gearhead_nm <= dt.gearhead_max_output_torque_nm;
    row.interaction_holds = row.peak_qh_nm <= kInteractionTargetNm;
    rows.push_back(row);
  }
  return rows;
}

}  // namespace hybridarm::core
