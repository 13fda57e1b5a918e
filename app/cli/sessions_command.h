#pragma once
/// `hybridarm-cli sessions list|show|export|progress|report|plot`: the review side of the session
/// store from the command line, and the default database path shared with `run --db` and the GUI.
/// Thread: the caller's (main). Throws UsageError (exit code 2) for a bad command line and
/// core::StoreError (exit code 1) when the database refuses or lacks what was asked for.

#include <QCommandLineOption>
#include <QCommandLineParser>
#include <QString>
#include <QStringList>

#include <cstdint>
#include <memory>

namespace hybridarm::core {
class SessionReview;
}  // namespace hybridarm::core

namespace hybridarm::app {

/// args[0] is the program ("hybridarm-cli sessions"), args[1] the subcommand. Returns the exit
/// code.
int runSessionsCommand(const QStringList& args);

/// $XDG_DATA_HOME/HybridArm/hybridarm/hybridarm.sqlite, or ~/.local/share/HybridArm/hybridarm/...
/// when XDG_DATA_HOME is unset: the file the GUI uses (QStandardPaths::AppDataLocation for
/// organisation "HybridArm" and application "hybridarm"). With create_directory the directory is
/// made, mode 0700 (patient data), if it is missing.
QString defaultDatabasePath(bool create_directory);

/// --db FILE, shared by the `sessions` subcommands.
QCommandLineOption databaseOption();
/// The review of the database --db names (or the default one), permission warnings on stderr;
/// a missing file is a core::StoreError (kNotFound) that says how to name one.
std::unique_ptr<core::SessionReview> openDatabaseReview(const QCommandLineParser& parser);
/// Parses a subcommand that takes the session ID as its one positional argument; false when
/// --help was given (the help printed). Throws UsageError for no, several or a bad ID.
bool parseSessionIdArgument(QCommandLineParser& parser, const QStringList& args, std::int64_t& id);
/// `sessions progress --patient CODE [--csv FILE]` (progress_command.cpp).
int runProgressCommand(const QStringList& args);
/// `sessions report ID --pdf FILE [--with-name]` and `sessions plot ID --channels A,B [--from S]
/// [--to S] --out FILE.png|.pdf` (figure_commands.cpp); they need a QApplication.
int runReportCommand(const QStringList& args);
int runPlotCommand(const QStringList& args);

}  // namespace hybridarm::app
