#pragma once
/// Small helpers shared by the CLI commands: argument parsing with clear errors.

#include <QCommandLineParser>
#include <QCoreApplication>
#include <QString>
#include <optional>
#include <stdexcept>

namespace hybridarm::app {

/// An invalid command line: the message is printed and the exit code is 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The subcommand's help. Qt's usage line names the executable as it was started; this one names
/// the command as args[0] does ("hybridarm-cli sessions export"), which is what a user types.
inline QString commandHelpText(const QCommandLineParser& parser, const QStringList& args) {
  QString text = parser.helpText();
  const QString usage = QStringLiteral("Usage: ") + QCoreApplication::arguments().constFirst();
  if (!args.isEmpty() && text.startsWith(usage)) {
    text.replace(0, usage.size(), QStringLiteral("Usage: ") + args.constFirst());
  }
  return text;
}

/// Parses the subcommand's arguments; prints help and returns false when --help was given.
/// Throws UsageError on an unknown option or a stray positional argument.
inline bool parseOrHelp(QCommandLineParser& parser, const QStringList& args) {
  if (!parser.parse(args)) throw UsageError(parser.errorText().toStdString());
  if (parser.isSet(QStringLiteral("help"))) {
    std::fputs(qPrintable(commandHelpText(parser, args)), stdout);
    return false;
  }
  if (!parser.positionalArguments().isEmpty()) {
    throw UsageError("unexpected argument '" + parser.positionalArguments().front().toStdString() +
                     "'");
  }
  return true;
}

/// The option's value as a number, its default when not given.
inline double numberValue(const QCommandLineParser& parser, const QString& name) {
  bool ok = false;
  const QString text = parser.value(name);
  const double v = text.toDouble(&ok);
  if (!ok)
    throw UsageError("--" + name.toStdString() + ": '" + text.toStdString() + "' is not a number");
  return v;
}

inline double requireNumber(const QCommandLineParser& parser, const QString& name) {
  if (!parser.isSet(name)) throw UsageError("--" + name.toStdString() + " is required");
  bool ok = false;
  const QString text = parser.value(name);
  const double v = text.toDouble(&ok);
  if (!ok)
    throw UsageError("--" + name.toStdString() + ": '" + text.toStdString() + "' is not a number");
  return v;
}

inline int requireInteger(const QCommandLineParser& parser, const QString& name) {
  if (!parser.isSet(name)) throw UsageError("--" + name.toStdString() + " is required");
  bool ok = false;
  const QString text = parser.value(name);
  const int v = text.toInt(&ok);
  if (!ok)
    throw UsageError("--" + name.toStdString() + ": '" + text.toStdString() +
                     "' is not an integer");
  return v;
}

}  // namespace hybridarm::app
