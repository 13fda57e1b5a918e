#include <cstdio>

#include "app/cli/cli_support.h"
#include "app/cli/commands.h"
#include "app/common/profile_option.h"
#include "core/control/pressure_allocation.h"
#include "core/model/units.h"

namespace hybridarm::app {

namespace {

void addBalanceOptions(QCommandLineParser& parser) {
  parser.setApplicationDescription(
      QStringLiteral("Finds the bundle pressures (pa, pb) whose pneumatic torque Qp (1)-(3) "
                     "balances gravity (10) at "
                     "the position q0, and the passive stiffness they give there."));
  parser.addHelpOption();
  parser.addOption({QStringLiteral("q0"), QStringLiteral("Position to balance at [deg]."),
                    QStringLiteral("DEG")});
  parser.addOption(
      {QStringLiteral("load"),
       QStringLiteral("patient (exoskeleton alone, 4.1) or robot (exoskeleton + arm, 4.2)."),
       QStringLiteral("LOAD"), QStringLiteral("patient")});
  parser.addOption({QStringLiteral("cocontraction"),
                    QStringLiteral("Pressure of the less loaded bundle [kPa] (default 0)."),
                    QStringLiteral("KPA"), QStringLiteral("0")});
  parser.addOption({QStringLiteral("profile"),
                    QStringLiteral("Device profile (default: built-in paper-j2)."),
                    QStringLiteral("FILE")});
}

/// What `balance` was asked, checked against the joint's range and the bundles' ratings.
struct BalanceRequest {
  double q0_deg = 0.0;
  double cocontraction_kpa = 0.0;
  bool robot = false;  ///< the exoskeleton with the arm (4.2), else alone (4.1)
};

BalanceRequest balanceRequest(const QCommandLineParser& parser, const core::JointProfile& joint) {
  BalanceRequest r;
  r.q0_deg = requireNumber(parser, QStringLiteral("q0"));
  r.cocontraction_kpa = numberValue(parser, QStringLiteral("cocontraction"));
  const QString load_name = parser.value(QStringLiteral("load"));
  if (load_name != QLatin1String("patient") && load_name != QLatin1String("robot")) {
    throw UsageError("--load: '" + load_name.toStdString() + "' is not one of patient, robot");
  }
  r.robot = load_name == QLatin1String("robot");
  const auto& g = joint.params.geometry;
  const auto& pn = joint.params.pneumatics;
  if (r.q0_deg < core::radToDeg(g.range_min_rad) || r.q0_deg > core::radToDeg(g.range_max_rad)) {
    throw UsageError("--q0 = " + QString::number(r.q0_deg).toStdString() +
                     " deg is outside the joint's range [" +
                     QString::number(core::radToDeg(g.range_min_rad)).toStdString() + ", " +
                     QString::number(core::radToDeg(g.range_max_rad)).toStdString() + "] deg");
  }
  const double p_max = std::min(pn.bundle_a.max_pressure_kpa, pn.bundle_b.max_pressure_kpa);
  if (r.cocontraction_kpa < 0.0 || r.cocontraction_kpa > p_max) {
    throw UsageError("--cocontraction must lie in [0, " + QString::number(p_max).toStdString() +
                     "] kPa");
  }
  return r;
}

}  // namespace

int runBalanceCommand(const QStringList& args) {
  QCommandLineParser parser;
  addBalanceOptions(parser);
  if (!parseOrHelp(parser, args)) return kExitOk;
  const LoadedProfile loaded = loadProfileOption(parser.value(QStringLiteral("profile")));
  const core::JointProfile& joint = loaded.profile.drivenJoint();
  const BalanceRequest r = balanceRequest(parser, joint);
  const auto& g = joint.params.geometry;
  const auto& pn = joint.params.pneumatics;
  const auto& load = r.robot ? joint.loads.exoskeleton_with_arm : joint.loads.exoskeleton;
  const core::BundleMounting mount{g.bundle_q_min_rad, g.bundle_q_max_rad};
  const double q0 = core::degToRad(r.q0_deg);
  const auto p = core::balanceGravity(pn, g.pulley_radius_m, mount, load,
                                      loaded.profile.gravity_m_s2, q0, r.cocontraction_kpa);
  const double qg = core::gravityTorque(load, loaded.profile.gravity_m_s2, q0);
  const double k = core::pneumaticStiffness(pn, g.pulley_radius_m, mount, p.pa_kpa, p.pb_kpa, q0);
  std::printf("gravity balance at q0 = %.2f deg, load %s (%.3f kg)\n", r.q0_deg,
              r.robot ? "exoskeleton + arm" : "exoskeleton", load.mass_kg);
  std::printf("  pa = %.2f kPa   pb = %.2f kPa\n", p.pa_kpa, p.pb_kpa);
  std::printf("  Qg (10) = %.4f N m   Qp (3) = %.4f N m   residual = %.4f N m\n", qg, p.qp_nm,
              qg - p.qp_nm);
  std::printf("  passive stiffness -dQp/dq = %.3f N m/rad\n", k);
  if (p.saturated) {
    std::printf(
        "  not balanced: the bundle would need more than its maximum pressure; the residual is "
        "left to the motor\n");
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace hybridarm::app
