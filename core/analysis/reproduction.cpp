#include "core/analysis/reproduction.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>
#include <stdexcept>

#include "core/model/units.h"

namespace hybridarm::core {
namespace {

constexpr double kPaperQ0Deg = 235.0;
constexpr double kPatientQmDeg = 55.0;
constexpr double kRobotQmDeg = 40.0;
constexpr double kInteractionClaimNm = 1.6;  // section 4.1, Figure 7

using Extract = std::function<double(const RunSample&)>;

Series makeSeries(const std::vector<RunSample>& run, std::string symbol, std::string label,
                  const Extract& extract, bool alternative = false) {
  Series s;
  s.symbol = std::move(symbol);
  s.unit = "N m";
  s.label = std::move(label);
  s.alternative = alternative;
  s.values.reserve(run.size());
  for (const auto& sample : run) s.values.push_back(extract(sample));
  return s;
}

Figure makeFigure(std::string id, std::string title, std::string y_label,
                  const std::vector<RunSample>& run) {
  Figure f;
  f.id = std::move(id);
  f.title = std::move(title);
  f.y_label = std::move(y_label);
  f.t_s.reserve(run.size());
  f.q_deg.reserve(run.size());
  for (const auto& s : run) {
    f.t_s.push_back(s.t_s);
    f.q_deg.push_back(radToDeg(s.kinematics.q_rad));
  }
  return f;
}

void addResistanceParts(Figure& f, const std::vector<RunSample>& run) {
  f.series.push_back(makeSeries(run, "QJm", "QJm motor inertia (12)", [](const RunSample& s) {
    return s.torques.resistance.motor_inertia_nm;
  }));
  f.series.push_back(makeSeries(run, "QJl", "QJl load inertia (13)", [](const RunSample& s) {
    return s.torques.resistance.load_inertia_nm;
  }));
  f.series.push_back(makeSeries(run, "Qfr", "Qfr friction (11)", [](const RunSample& s) {
    return s.torques.resistance.friction_nm;
  }));
  f.series.push_back(makeSeries(run, "Qg", "Qg gravity (10)", [](const RunSample& s) {
    return s.torques.resistance.gravity_nm;
  }));
}

std::string pressuresText(double pa, double pb) {
  std::ostringstream s;
  s << "pa=" << pa << "kPa pb=" << pb << "kPa";
  return s.str();
}

double peakAbs(const std::vector<RunSample>& run, const Extract& extract) {
  double peak = 0.0;
  for (const auto& s : run) peak = std::max(peak, std::abs(extract(s)));
  return peak;
}

}  // namespace

SimulationCase paperPatientInChargeCase(const JointProfile& joint, double gear_ratio) {
  SimulationCase c;
  c.mode = TherapyMode::kPatientInCharge;
  c.load = joint.loads.exoskeleton;
  c.c =
      efficiencyFunction(PowerFlow::kLoadDrivesMotor, joint.params.drive_train.gearhead_efficiency);
  c.gear_ratio = gear_ratio;
  c.pa_kpa = 10.0;
  c.pb_kpa = 0.0;
  c.motion.q0_rad = degToRad(kPaperQ0Deg);
  c.motion.qm_rad = degToRad(kPatientQmDeg);
  return c;
}

SimulationCase paperRobotInChargeCase(const JointProfile& joint) {
  SimulationCase c;
  c.mode = TherapyMode::kRobotInCharge;
  c.load = joint.loads.exoskeleton_with_arm;
  c.c =
      efficiencyFunction(PowerFlow::kMotorDrivesLoad, joint.params.drive_train.gearhead_efficiency);
  c.gear_ratio = joint.params.drive_train.gearRatio();
  c.pa_kpa = 300.0;
  c.pb_kpa = 0.0;
  c.motion.q0_rad = degToRad(kPaperQ0Deg);
  c.motion.qm_rad = degToRad(kRobotQmDeg);
  return c;
}

std::vector<RunSample> simulateImposedMotion(const JointParams& joint, double gravity_m_s2,
                                             const SimulationCase& run, double sample_period_s) {
  if (!(sample_period_s > 0.0) || !std::isfinite(sample_period_s)) {
    throw std::invalid_argument("sample period must be a positive number of seconds");
  }
  const double span = run.motion.t_end_s - run.motion.t_start_s;
  if (!(span > 0.0))
    throw std::invalid_argument("the motion's end time must be after its start time");
  EvaluationConditions cond;
  cond.gear_ratio = run.gear_ratio;
  cond.c = run.c;
  cond.gravity_m_s2 = gravity_m_s2;
  cond.mounting = run.motion.paperMounting();
  cond.pa_kpa = run.pa_kpa;
  cond.pb_kpa = run.pb_kpa;
  // Sample count from the interval so that both ends are included without accumulating rounding.
  const auto count = static_cast<std::size_t>(std::llround(span / sample_period_s)) + 1;
  std::vector<RunSample> out;
  out.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    RunSample s;
    s.t_s = run.motion.t_start_s + span * static_cast<double>(i) / static_cast<double>(count - 1);
    s.kinematics = run.motion.at(s.t_s);
    s.torques = evaluateJoint(joint, run.load, cond, s.kinematics);
    out.push_back(s);
  }
  return out;
}

const Figure* Reproduction::find(std::string_view id) const {
  for (const auto& f : figures) {
    if (f.id == id) return &f;
  }
  return nullptr;
}

std::pair<double, double> seriesRange(const Series& s) {
  if (s.values.empty()) return {0.0, 0.0};
  const auto [lo, hi] = std::minmax_element(s.values.begin(), s.values.end());
  return {*lo, *hi};
}

void writeFigureCsv(const Figure& figure, std::ostream& out) {
  const auto old_precision = out.precision(10);
  out << "t [s],q [deg]";
  for (const auto& s : figure.series) out << ',' << s.symbol << " [" << s.unit << ']';
  out << '\n';
  for (std::size_t i = 0; i < figure.t_s.size(); ++i) {
    out << figure.t_s[i] << ',' << figure.q_deg[i];
    for (const auto& s : figure.series) out << ',' << s.values[i];
    out << '\n';
  }
  out.precision(old_precision);
}

double seriesPeakAbs(const Series& s) {
  double peak = 0.0;
  for (double v : s.values) peak = std::max(peak, std::abs(v));
  return peak;
}

namespace {

/// The paper's four runs (section 4) and their labelled alternatives (the other bundle
/// pressurised).
struct PaperRuns {
  SimulationCase study, patient, patient_alt, robot, robot_alt;
  std::vector<RunSample> run_study, run_patient, run_patient_alt, run_robot, run_robot_alt;
};

PaperRuns runPaperCases(const JointProfile& joint, double gravity_m_s2,
                        const ReproductionOptions& options) {
  const double period = 1.0 / options.sample_rate_hz;
  PaperRuns r;
  // 4.1 patient in charge.
  r.study = paperPatientInChargeCase(joint, options.study_gear_ratio);
  r.study.pa_kpa = options.patient_pa_kpa;
  r.study.pb_kpa = options.patient_pb_kpa;
  r.patient = paperPatientInChargeCase(joint, options.patient_gear_ratio);
  r.patient.pa_kpa = options.patient_pa_kpa;
  r.patient.pb_kpa = options.patient_pb_kpa;
  r.patient_alt = r.patient;
  std::swap(r.patient_alt.pa_kpa, r.patient_alt.pb_kpa);
  // 4.2 robot in charge.
  r.robot = paperRobotInChargeCase(joint);
  r.robot.pa_kpa = options.robot_pa_kpa;
  r.robot.pb_kpa = options.robot_pb_kpa;
  r.robot_alt = r.robot;
  std::swap(r.robot_alt.pa_kpa, r.robot_alt.pb_kpa);
  const auto run = [&](const SimulationCase& c) {
    return simulateImposedMotion(joint.params, gravity_m_s2, c, period);
  };
  r.run_study = run(r.study);
  r.run_patient = run(r.patient);
  r.run_patient_alt = run(r.patient_alt);
  r.run_robot = run(r.robot);
  r.run_robot_alt = run(r.robot_alt);
  return r;
}

double qpOf(const RunSample& s) { return s.torques.pneumatic.torque_nm; }
double qrOf(const RunSample& s) { return s.torques.resistance.total_nm; }
double netOf(const RunSample& s) { return s.torques.net_nm; }
double qmOf(const RunSample& s) { return s.torques.motor_nm; }

std::string gearText(double n) {
  std::ostringstream s;
  s << "n = " << n;
  return s.str();
}

std::string alternativeText(const SimulationCase& alt) {
  return "alternative " + pressuresText(alt.pa_kpa, alt.pb_kpa);
}

/// Figures 5a-7: patient in charge.
void addPatientFigures(Reproduction& rep, const PaperRuns& r, bool alternatives) {
  const std::string printed = pressuresText(r.patient.pa_kpa, r.patient.pb_kpa);
  const std::string alt = alternativeText(r.patient_alt);
  Figure f5a = makeFigure(
      "fig5a",
      "Fig. 5a  Resistance torques (9), patient in charge, " + gearText(r.study.gear_ratio),
      "torque [N m]", r.run_study);
  addResistanceParts(f5a, r.run_study);
  rep.figures.push_back(std::move(f5a));
  Figure f5b = makeFigure(
      "fig5b",
      "Fig. 5b  Resistance torques (9), patient in charge, " + gearText(r.patient.gear_ratio),
      "torque [N m]", r.run_patient);
  addResistanceParts(f5b, r.run_patient);
  rep.figures.push_back(std::move(f5b));
  Figure f6 = makeFigure(
      "fig6", "Fig. 6  Total resistance Qr and pneumatic torque Qp, patient in charge, " + printed,
      "torque [N m]", r.run_patient);
  f6.series.push_back(makeSeries(r.run_patient, "Qr", "Qr total resistance (9)", qrOf));
  f6.series.push_back(makeSeries(r.run_patient, "Qp", "Qp pneumatic (3), " + printed, qpOf));
  if (alternatives)
    f6.series.push_back(makeSeries(r.run_patient_alt, "Qp_alt", "Qp " + alt, qpOf, true));
  rep.figures.push_back(std::move(f6));
  Figure f7 = makeFigure("fig7", "Fig. 7  Interaction torque Qh (14), patient in charge",
                         "torque [N m]", r.run_patient);
  f7.references = {{kInteractionClaimNm, "paper's claim: |Qh| <= 1.6 N m"},
                   {-kInteractionClaimNm, ""}};
  f7.series.push_back(makeSeries(r.run_patient, "Qh", "Qh interaction (14), " + printed, netOf));
  if (alternatives)
    f7.series.push_back(makeSeries(r.run_patient_alt, "Qh_alt", "Qh " + alt, netOf, true));
  rep.figures.push_back(std::move(f7));
}

/// Figures 8-10b: robot in charge.
void addRobotFigures(Reproduction& rep, const PaperRuns& r, const DriveTrainParams& dt,
                     bool alternatives) {
  const std::string printed = pressuresText(r.robot.pa_kpa, r.robot.pb_kpa);
  const std::string alt = alternativeText(r.robot_alt);
  Figure f8 =
      makeFigure("fig8", "Fig. 8  Resistance torques (9), robot in charge, exoskeleton + arm",
                 "torque [N m]", r.run_robot);
  addResistanceParts(f8, r.run_robot);
  rep.figures.push_back(std::move(f8));
  Figure f9 = makeFigure(
      "fig9", "Fig. 9  Total resistance Qr and pneumatic torque Qp, robot in charge, " + printed,
      "torque [N m]", r.run_robot);
  f9.series.push_back(makeSeries(r.run_robot, "Qr", "Qr total resistance (9)", qrOf));
  f9.series.push_back(makeSeries(r.run_robot, "Qp", "Qp pneumatic (3), " + printed, qpOf));
  if (alternatives)
    f9.series.push_back(makeSeries(r.run_robot_alt, "Qp_alt", "Qp " + alt, qpOf, true));
  rep.figures.push_back(std::move(f9));
  Figure f10a = makeFigure("fig10a", "Fig. 10a  Electric drive command Qe (15) at the joint",
                           "torque [N m]", r.run_robot);
  f10a.series.push_back(makeSeries(r.run_robot, "Qe", "Qe at the joint (15), " + printed, netOf));
  if (alternatives)
    f10a.series.push_back(makeSeries(r.run_robot_alt, "Qe_alt", "Qe " + alt, netOf, true));
  rep.figures.push_back(std::move(f10a));
  Figure f10b = makeFigure("fig10b", "Fig. 10b  Motor torque Qm (16) at the motor axis",
                           "torque [N m]", r.run_robot);
  f10b.references = {
      {dt.motor_nominal_torque_nm, "motor nominal torque (continuous limit)"},
      {-dt.motor_nominal_torque_nm, ""},
      {dt.gearheadLimitedMotorTorqueNm(), "gearhead 7 N m output limit, at the motor axis"},
      {-dt.gearheadLimitedMotorTorqueNm(), ""}};
  f10b.series.push_back(makeSeries(r.run_robot, "Qm", "Qm at the motor (16), " + printed, qmOf));
  if (alternatives)
    f10b.series.push_back(makeSeries(r.run_robot_alt, "Qm_alt", "Qm " + alt, qmOf, true));
  rep.figures.push_back(std::move(f10b));
}

/// The paper's two claims, printed and alternative runs, with the computed peaks.
void addClaims(Reproduction& rep, const PaperRuns& r, const DriveTrainParams& dt,
               bool alternatives) {
  const auto add = [&](std::string figure, std::string statement, std::string series, bool alt,
                       double limit, double peak) {
    rep.claims.push_back(
        {std::move(figure), std::move(statement), std::move(series), alt, limit, peak, "N m"});
  };
  add("fig7", "Qh does not exceed 1.6 Nm", "Qh", false, kInteractionClaimNm,
      peakAbs(r.run_patient, netOf));
  if (alternatives) {
    add("fig7", "Qh does not exceed 1.6 Nm", "Qh_alt", true, kInteractionClaimNm,
        peakAbs(r.run_patient_alt, netOf));
  }
  add("fig10b", "Qm does not exceed the motor's nominal torque", "Qm", false,
      dt.motor_nominal_torque_nm, peakAbs(r.run_robot, qmOf));
  if (alternatives) {
    add("fig10b", "Qm does not exceed the motor's nominal torque", "Qm_alt", true,
        dt.motor_nominal_torque_nm, peakAbs(r.run_robot_alt, qmOf));
  }
}

/// Why the printed robot-in-charge pressures do not balance gravity, with the figures at q0.
std::string robotBalanceNote(const JointProfile& joint, double gravity_m_s2, const PaperRuns& r) {
  const SimulationCase& robot = r.robot;
  const double qp_at_q0 =
      pneumaticTorque(joint.params.pneumatics, joint.params.geometry.pulley_radius_m,
                      robot.motion.paperMounting(), robot.pa_kpa, robot.pb_kpa, robot.motion.q0_rad)
          .torque_nm;
  const double qg_at_q0 = gravityTorque(robot.load, gravity_m_s2, robot.motion.q0_rad);
  std::ostringstream note;
  note << "Printed robot-in-charge run (" << pressuresText(robot.pa_kpa, robot.pb_kpa)
       << "): at q0 = " << radToDeg(robot.motion.q0_rad) << " deg, Qg = " << qg_at_q0
       << " N m while Qp = " << qp_at_q0
       << " N m. By (1)-(3) pressurising bundle a lowers Qp, so the printed pressures add to the "
          "motor's load rather than balancing gravity, although the text calls the pneumatic drive "
          "a "
          "gravity balancer. The labelled alternative applies the same pressure to bundle b ("
       << pressuresText(r.robot_alt.pa_kpa, r.robot_alt.pb_kpa)
       << "); the printed run stays the reproduction.";
  return note.str();
}

}  // namespace

Reproduction reproducePaper(const JointProfile& joint, double gravity_m_s2,
                            const ReproductionOptions& options) {
  if (!(options.sample_rate_hz > 0.0)) throw std::invalid_argument("sample rate must be positive");
  const auto& dt = joint.params.drive_train;
  const PaperRuns runs = runPaperCases(joint, gravity_m_s2, options);
  Reproduction rep;
  addPatientFigures(rep, runs, options.with_alternatives);
  addRobotFigures(rep, runs, dt, options.with_alternatives);
  addClaims(rep, runs, dt, options.with_alternatives);
  rep.notes.push_back(robotBalanceNote(joint, gravity_m_s2, runs));
  rep.notes.push_back(
      "Equations (6)-(8) are used as printed with omega(t) = t; with a rising frequency (7) and "
      "(8) are "
      "not the exact derivatives of (6) (see docs/model.md).");
  return rep;
}

}  // namespace hybridarm::core
