// `hybridarm-cli can load|decode`: the tools around the bus (issue #7 §6). `load` computes the
// bus load of the profile's CANopen traffic at a control rate and refuses one above 80 %; `decode`
// replays a candump capture into the project's DBC decoders, frame by frame or summed up.
#include <QCommandLineParser>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>

#include "app/cli/cli_support.h"
#include "app/cli/commands.h"
#include "app/common/profile_option.h"
#include "device/can/canopen/can_bus_config.h"
#include "device/can/canopen/project_dbc.h"
#include "device/can/transport/bus_load.h"
#include "device/can/transport/dbc.h"

namespace hybridarm::app {
namespace {

constexpr const char* kCanUsage =
    "Usage: hybridarm-cli can load [--profile FILE] [--rate HZ]\n"
    "       hybridarm-cli can decode CAPTURE [--dbc FILE] [--summary]\n"
    "\n"
    "  load    bus load of the profile's SYNC, PDOs and heartbeats at the control rate (default\n"
    "          1000 Hz), worst-case bit stuffing; a load above 80 % is refused (exit code 2)\n"
    "  decode  a candump log ('(seconds.micros) iface ID#DATA' lines) decoded with the project's\n"
    "          DBC (resources/can/hybridarm.dbc, compiled in) or --dbc FILE; --summary counts\n"
    "          frames per message instead of printing each\n";

std::string readFile(const QString& path, const char* what) {
  std::ifstream in(path.toStdString(), std::ios::binary);
  if (!in) throw UsageError(std::string("cannot open ") + what + " '" + path.toStdString() + "'");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

int runLoad(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription(
      QStringLiteral("Bus load of the device profile's CANopen traffic."));
  parser.addHelpOption();
  parser.addOption({QStringLiteral("profile"),
                    QStringLiteral("Device profile (default: built-in paper-j2)."),
                    QStringLiteral("FILE")});
  parser.addOption({QStringLiteral("rate"), QStringLiteral("Control rate [Hz] (1000)."),
                    QStringLiteral("HZ"), QStringLiteral("1000")});
  if (!parseOrHelp(parser, args)) return kExitOk;
  const double rate = numberValue(parser, QStringLiteral("rate"));
  if (!(rate >= 10.0 && rate <= 10000.0)) throw UsageError("--rate must lie in [10, 10000] Hz");
  const LoadedProfile loaded = loadProfileOption(parser.value(QStringLiteral("profile")));
  // makeCanBusConfig validates the "can" section and refuses a load above 80 % (ProfileError).
  const device::can::CanBusConfig config =
      device::can::makeCanBusConfig(loaded.profile, 1.0 / rate);
  std::printf("interface %s, %d bit/s, control rate %.0f Hz\n", config.interface_name.c_str(),
              config.bitrate_bit_s, rate);
  std::printf("%-28s %6s %10s %12s\n", "frame", "bytes", "rate [Hz]", "bits/frame");
  for (const auto& f : config.bus_frames) {
    std::printf("%-28s %6u %10.1f %12u\n", f.name.c_str(), f.dlc, f.rate_hz,
                device::can::canFrameBits(f.dlc, f.extended, f.remote));
  }
  std::printf("%s\n",
              device::can::describeBusLoad(config.bus_frames, config.bitrate_bit_s).c_str());
  return kExitOk;
}

int runDecode(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription(
      QStringLiteral("Decodes a candump capture with the project's DBC."));
  parser.addHelpOption();
  parser.addPositionalArgument(QStringLiteral("capture"), QStringLiteral("candump log file"));
  parser.addOption({QStringLiteral("dbc"),
                    QStringLiteral("DBC file (default: the project's, compiled in)."),
                    QStringLiteral("FILE")});
  parser.addOption(
      {QStringLiteral("summary"), QStringLiteral("Count frames per message instead.")});
  // Not parseOrHelp(): this subcommand takes a positional argument.
  if (!parser.parse(args)) throw UsageError(parser.errorText().toStdString());
  if (parser.isSet(QStringLiteral("help"))) {
    std::fputs(qPrintable(commandHelpText(parser, args)), stdout);
    return kExitOk;
  }
  if (parser.positionalArguments().size() != 1)
    throw UsageError("give exactly one candump capture file");
  const std::string log = readFile(parser.positionalArguments().front(), "capture");
  const std::string dbc_text = parser.isSet(QStringLiteral("dbc"))
                                   ? readFile(parser.value(QStringLiteral("dbc")), "DBC file")
                                   : std::string(device::can::projectDbcText());
  const device::can::DecodedLog decoded = device::can::decodeCandumpWithDbc(log, dbc_text);
  if (!decoded.ok()) throw UsageError(decoded.error);

  if (parser.isSet(QStringLiteral("summary"))) {
    std::map<std::string, std::size_t> counts;
    std::size_t unknown = 0;
    for (const auto& r : decoded.records) {
      if (r.message_name.empty()) {
        ++unknown;
      } else {
        ++counts[r.message_name];
      }
    }
    std::printf("%zu frames, %zu not in the DBC\n", decoded.records.size(), unknown);
    for (const auto& [name, n] : counts) std::printf("%-28s %10zu\n", name.c_str(), n);
    return kExitOk;
  }
  for (const auto& r : decoded.records) {
    const auto& f = r.record.frame;
    std::printf("%lld.%06lld %s %03X %s", static_cast<long long>(f.timestamp_ns / 1'000'000'000),
                static_cast<long long>((f.timestamp_ns / 1000) % 1'000'000),
                r.record.interface.c_str(), f.id,
                r.message_name.empty() ? "(not in the DBC)" : r.message_name.c_str());
    for (const auto& s : r.signals) {
      std::printf(" %s=%g%s%s", s.name.c_str(), s.physical, s.unit.empty() ? "" : " ",
                  s.unit.c_str());
      if (!s.value_name.empty()) std::printf(" (%s)", s.value_name.c_str());
    }
    if (!r.note.empty()) std::printf(" [%s]", r.note.c_str());
    std::printf("\n");
  }
  return kExitOk;
}

}  // namespace

int runCanCommand(const QStringList& args) {
  if (args.size() < 2 || args.at(1) == QLatin1String("--help") ||
      args.at(1) == QLatin1String("-h")) {
    std::fputs(kCanUsage, args.size() < 2 ? stderr : stdout);
    return args.size() < 2 ? kExitUsage : kExitOk;
  }
  const QString sub = args.at(1);
  QStringList rest = args;
  rest.removeAt(1);
  rest[0] = args.at(0) + QLatin1Char(' ') + sub;
  if (sub == QLatin1String("load")) return runLoad(rest);
  if (sub == QLatin1String("decode")) return runDecode(rest);
  throw UsageError("unknown subcommand '" + sub.toStdString() + "' (load, decode)");
}

}  // namespace hybridarm::app
