#pragma once
/// The hybridarm-cli subcommands. Each takes its own arguments (the command name first) and
/// returns a process exit code: 0 done, 1 failed while running, 2 invalid arguments.

#include <QStringList>

#include "core/analysis/arm_identification.h"

namespace hybridarm::app {

int runReproduceCommand(const QStringList& args);
int runSweepCommand(const QStringList& args);
int runBalanceCommand(const QStringList& args);
int runRunCommand(const QStringList& args);
int runCanCommand(const QStringList& args);
/// `identify --session ID [--db FILE] [--json]`: the load of a recorded session (#20).
int runIdentifyCommand(const QStringList& args);
/// `calibrate --patient-code CODE [--db FILE] [--range DEG..DEG]`: the guarded calibration of a
/// patient's arm, stored for their later sessions (#20).
int runCalibrateCommand(const QStringList& args);

/// The identification's table (identify, calibrate): each parameter, its 95 % interval and the
/// profile's value, the residual, and the refusal if any.
void printIdentifiedLoad(const core::IdentifiedLoad& r, const core::JointProfile& joint,
                         double gravity_m_s2);

}  // namespace hybridarm::app
