#pragma once
/// The reproduction of the paper's section 4: inverse dynamics of the imposed motion for the
/// "patient in charge" (4.1) and "robot in charge" (4.2) runs, the data of Figures 5a-10b, and the
/// check of the paper's two claims. Not real-time (allocates); deterministic.

#include <ostream>
#include <string>
#include <vector>

#include "core/analysis/imposed_motion.h"
#include "core/profile/device_profile.h"

namespace hybridarm::core {

enum class TherapyMode { kPatientInCharge, kRobotInCharge };

/// One simulated run, as section 4 specifies it.
struct SimulationCase {
  TherapyMode mode = TherapyMode::kPatientInCharge;
  LoadParams load;
  double c = 1.0;            ///< efficiency function C, fixed for the run as the paper does
  double gear_ratio = 20.0;  ///< n
  double pa_kpa = 0.0;
  double pb_kpa = 0.0;
  HarmonicSweep motion;
};

/// 4.1: exoskeleton only, C = eta, q0 = 235 deg, qm = 55 deg, pa = 10 kPa, pb = 0.
SimulationCase paperPatientInChargeCase(const JointProfile& joint, double gear_ratio);
/// 4.2: exoskeleton + arm, C = 1/eta, q0 = 235 deg, qm = 40 deg, pa = 300 kPa, pb = 0.
SimulationCase paperRobotInChargeCase(const JointProfile& joint);

struct RunSample {
  double t_s = 0.0;
  JointKinematics kinematics;
  JointTorques torques;
};

/// Evaluates the joint model along the case's motion from t_start to t_end inclusive, every
/// sample_period_s. Throws std::invalid_argument for a non-positive period or empty interval.
std::vector<RunSample> simulateImposedMotion(const JointParams& joint, double gravity_m_s2,
                                             const SimulationCase& run, double sample_period_s);

struct Series {
  std::string symbol;  ///< e.g. "QJm"
  std::string unit;    ///< e.g. "N m"
  std::string label;   ///< legend text
  std::vector<double> values;
  bool alternative = false;  ///< the labelled alternative configuration, not the printed run
};

/// A horizontal line drawn on a figure: a limit or a claim to compare against.
struct ReferenceLine {
  double value = 0.0;
  std::string label;
};

struct Figure {
  std::string id;  ///< "fig5a" .. "fig10b"
  std::string title;
  std::string y_label;  ///< with unit
  std::vector<double> t_s;
  std::vector<double> q_deg;
  std::vector<Series> series;
  std::vector<ReferenceLine> references;
};

struct Claim {
  std::string figure;     ///< where the paper makes it
  std::string statement;  ///< the paper's claim in words
  std::string series;     ///< the series it is checked on
  bool alternative = false;
  double limit = 0.0;
  double computed_peak = 0.0;  ///< max |value| over the run
  std::string unit;
  [[nodiscard]] bool holds() const { return computed_peak <= limit; }
};

struct ReproductionOptions {
  double sample_rate_hz = 1000.0;
  double patient_gear_ratio = 20.0;  ///< Figure 5b, 6, 7
  double study_gear_ratio = 90.0;    ///< Figure 5a
  double patient_pa_kpa = 10.0;
  double patient_pb_kpa = 0.0;
  double robot_pa_kpa = 300.0;
  double robot_pb_kpa = 0.0;
  bool with_alternatives = true;  ///< add the swapped-bundle configuration beside the printed one
};

struct Reproduction {
  std::vector<Figure> figures;
  std::vector<Claim> claims;
  std::vector<std::string> notes;
  [[nodiscard]] const Figure* find(std::string_view id) const;
};

/// Runs every simulation of section 4 on the given joint (J2) and builds Figures 5a-10b.
Reproduction reproducePaper(const JointProfile& joint, double gravity_m_s2,
                            const ReproductionOptions& options = {});

/// Writes a figure as CSV: t, q and every series, units in the header ("t [s],q [deg],QJm [N m]").
void writeFigureCsv(const Figure& figure, std::ostream& out);

/// Smallest and largest value of a series.
std::pair<double, double> seriesRange(const Series& s);
/// max |v| of a series.
double seriesPeakAbs(const Series& s);

}  // namespace hybridarm::core
