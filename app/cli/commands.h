#pragma once
/// The hybridarm-cli subcommands. Each takes its own arguments (the command name first) and
/// returns a process exit code: 0 done, 1 failed while running, 2 invalid arguments.

#include <QStringList>

namespace hybridarm::app {

int runReproduceCommand(const QStringList& args);
int runSweepCommand(const QStringList& args);
int runBalanceCommand(const QStringList& args);
int runRunCommand(const QStringList& args);
int runCanCommand(const QStringList& args);
/// `identify --session ID [--db FILE] [--json]`: the load of a recorded session (#20).
int runIdentifyCommand(const QStringList& args);

}  // namespace hybridarm::app
