#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>

#include "app/cli/cli_support.h"
#include "app/cli/commands.h"
#include "app/cli/sessions_command.h"
#include "app/common/profile_option.h"
#include "core/analysis/arm_identification.h"
#include "core/model/units.h"
#include "core/session/arm_calibration.h"
#include "core/store/recorded_motion.h"
#include "core/store/session_review.h"

namespace hybridarm::app {

void printIdentifiedLoad(const core::IdentifiedLoad& r, const core::JointProfile& joint, double g) {
  const core::LoadParams& wa = joint.loads.exoskeleton_with_arm;
  const auto& d = joint.params.drive_train;
  std::printf("identified from %zu samples over %.1f deg of motion\n", r.rows,
              core::radToDeg(r.range_rad));
  std::printf("  %-28s %10s %10s %10s\n", "parameter", "value", "+-95 %", "profile");
  const auto line = [](const char* name, const core::Estimate& e, double profile) {
    std::printf("  %-28s %10.4f %10.4f %10.4f\n", name, e.value, e.ci95, profile);
  };
  line("M g l (10) [N m]", r.gravity_moment_nm, g * wa.mass_kg * wa.com_m.norm());
  std::printf("  %-28s %10.2f %10s %10.2f\n", "COM angle [deg]", core::radToDeg(r.com_angle_rad),
              "", core::radToDeg(std::atan2(wa.com_m.y(), wa.com_m.x())));
  line("Jl (13) [kg m^2]", r.inertia_kgm2, wa.inertia_kgm2);
  line("N (11) [N m s/rad]", r.viscous_nms, d.viscous_friction_nms);
  line("Tc (11) [N m]", r.coulomb_nm, d.coulomb_friction_nm);
  std::printf("  residual RMS %.3f N m (%.1f %% of the known torques)\n", r.residual_rms_nm,
              100.0 * r.relative_residual);
  if (!r.accepted()) std::printf("refused: %s\n", r.refusal.c_str());
}

int runIdentifyCommand(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral(
      "Identifies the joint's load (the arm's weight, its inertia, the joint's friction) by least "
      "squares from a recorded session in which the device moved a relaxed arm (docs/control.md "
      "\"Identifying the arm\"). Refuses a fit that explains too little, with the reason."));
  parser.addHelpOption();
  parser.addOption(databaseOption());
  parser.addOption(
      {QStringLiteral("session"), QStringLiteral("The session's number."), QStringLiteral("ID")});
  parser.addOption({QStringLiteral("json"), QStringLiteral("Print the result as JSON.")});
  if (!parseOrHelp(parser, args)) return kExitOk;
  const int id = requireInteger(parser, QStringLiteral("session"));
  if (id <= 0) throw UsageError("--session must be a session's number, as `sessions list` shows");
  const auto review = openDatabaseReview(parser);
  const core::RecordedMotion motion = core::loadRecordedMotion(*review, id);
  const core::JointProfile& joint = motion.profile.drivenJoint();
  const double g = motion.profile.gravity_m_s2;
  const core::IdentifiedLoad result = core::identifyLoad(joint, g, motion.input());
  if (parser.isSet(QStringLiteral("json"))) {
    std::printf("%s\n", core::identifiedLoadJson(result, joint, g).dump(2).c_str());
  } else {
    printIdentifiedLoad(result, joint, g);
  }
  return result.accepted() ? kExitOk : kExitFailure;
}

}  // namespace hybridarm::app
