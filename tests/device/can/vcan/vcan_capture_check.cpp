// Host side of device_can_vcan_test: checks a candump capture taken inside the qemu guest.
//   hybridarm_vcan_capture_check --capture FILE --dbc FILE [--all-known] [--sent FILE]
// The capture must not be empty, and every frame whose identifier the DBC defines must decode
// without error (its length matches); with --all-known every frame must be a DBC message or an
// error frame; with --sent the capture must hold exactly the frames of FILE (candump format), in
// order (identifier, format, dlc and data; times differ). Prints the decoded capture and a count
// per message; exit 0 when all holds, 1 when not, 2 on bad arguments or unreadable files.

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "device/can/transport/dbc.h"

namespace {

using namespace hybridarm::device::can;

bool readFile(const std::string& path, std::string& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::stringstream s;
  s << in.rdbuf();
  out = s.str();
  return true;
}

std::string frameText(const CanFrame& f) {
  CanFrame untimed = f;
  untimed.timestamp_ns = 0;
  return formatCandumpLine(untimed, "x").substr(22);
}

}  // namespace

int main(int argc, char** argv) {
  std::string capture_path, dbc_path, sent_path;
  bool all_known = false;
  bool bad_usage = false;
  for (int i = 1; i < argc; ++i) {
    const std::string opt = argv[i];
    const bool has_value = i + 1 < argc;
    if (opt == "--all-known") {
      all_known = true;
    } else if (opt == "--capture" && has_value) {
      capture_path = argv[++i];
    } else if (opt == "--dbc" && has_value) {
      dbc_path = argv[++i];
    } else if (opt == "--sent" && has_value) {
      sent_path = argv[++i];
    } else {
      std::fprintf(stderr, "vcan capture check: unknown option or missing value '%s'\n",
                   opt.c_str());
      bad_usage = true;
    }
  }
  if (bad_usage || capture_path.empty() || dbc_path.empty()) {
    std::fprintf(stderr, "usage: %s --capture FILE --dbc FILE [--all-known] [--sent FILE]\n",
                 argv[0]);
    return 2;
  }
  std::string capture, dbc_text, sent_text;
  if (!readFile(capture_path, capture) || !readFile(dbc_path, dbc_text) ||
      (!sent_path.empty() && !readFile(sent_path, sent_text))) {
    std::fprintf(stderr, "vcan capture check: cannot read %s, %s or %s\n", capture_path.c_str(),
                 dbc_path.c_str(), sent_path.c_str());
    return 2;
  }
  const DecodedLog decoded = decodeCandumpWithDbc(capture, std::string_view(dbc_text));
  if (!decoded.ok()) {
    std::printf("FAIL %s: %s\n", capture_path.c_str(), decoded.error.c_str());
    return 1;
  }
  int failures = 0;
  std::map<std::string, int> per_message;
  if (decoded.records.empty()) {
    std::printf("FAIL the capture %s is empty: candump saw no frame\n", capture_path.c_str());
    ++failures;
  }
  for (const DecodedRecord& r : decoded.records) {
    std::string line = frameText(r.record.frame) + "  " +
                       (r.message_name.empty() ? "<not in the DBC>" : r.message_name);
    for (const DecodedSignal& s : r.signals) {
      char value[64];
      std::snprintf(value, sizeof(value), "%g", s.physical);
      line += " " + s.name + "=" + value + (s.unit.empty() ? "" : " " + s.unit);
    }
    if (!r.note.empty()) line += " (" + r.note + ")";
    const bool is_error = (r.record.frame.flags & CanFrame::kError) != 0;
    const bool is_remote = (r.record.frame.flags & CanFrame::kRemote) != 0;
    const bool in_dbc = !r.message_name.empty();
    const bool known = in_dbc ? (is_error || is_remote || r.note.empty()) : !all_known;
    ++per_message[in_dbc ? r.message_name : "<not in the DBC>"];
    if (!known) ++failures;
    std::printf("%s %s\n", known ? "    " : "FAIL", line.c_str());
  }
  for (const auto& [name, count] : per_message) std::printf("%6d  %s\n", count, name.c_str());
  if (!sent_path.empty()) {
    const CandumpLogResult sent = parseCandumpLog(sent_text);
    if (!sent.ok()) {
      std::printf("FAIL %s: %s\n", sent_path.c_str(), sent.error.c_str());
      return 1;
    }
    const std::size_t n = std::min(sent.records.size(), decoded.records.size());
    for (std::size_t i = 0; i < n; ++i) {
      const CanFrame& a = sent.records[i].frame;
      const CanFrame& b = decoded.records[i].record.frame;
      if (a.id != b.id || a.flags != b.flags || a.dlc != b.dlc || a.data != b.data) {
        std::printf("FAIL frame %zu: sent %s, candump saw %s\n", i + 1, frameText(a).c_str(),
                    frameText(b).c_str());
        ++failures;
      }
    }
    if (sent.records.size() != decoded.records.size()) {
      std::printf("FAIL %zu frames sent, candump saw %zu\n", sent.records.size(),
                  decoded.records.size());
      ++failures;
    }
  }
  std::printf("%s: %zu frames captured%s, %d failures\n", failures == 0 ? "PASS" : "FAIL",
              decoded.records.size(), sent_path.empty() ? "" : " and compared with those sent",
              failures);
  return failures == 0 ? 0 : 1;
}
