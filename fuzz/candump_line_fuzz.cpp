// Fuzzes the candump log parser with arbitrary text. Invariant: whatever parses writes back to a
// line that parses to the same frame (the writer and the strict parser agree).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "device/can/transport/candump_log.h"

using namespace hybridarm::device::can;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const CandumpLogResult log = parseCandumpLog(text);
  if (!log.ok() && log.error.rfind("line ", 0) != 0) __builtin_trap();
  for (const CandumpRecord& r : log.records) {
    const std::string line = formatCandumpLine(r.frame, r.interface);
    const CandumpLineResult back = parseCandumpLine(line);
    if (!back.record) __builtin_trap();
    const CanFrame& a = r.frame;
    const CanFrame& b = back.record->frame;
    if (a.id != b.id || a.flags != b.flags || a.dlc != b.dlc || a.data != b.data ||
        a.timestamp_ns != b.timestamp_ns || back.record->interface != r.interface) {
      __builtin_trap();
    }
  }
  return 0;
}
