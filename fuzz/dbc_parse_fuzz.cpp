// Fuzzes the DBC parser with arbitrary text, then decodes a frame made of the input's first bytes
// with every message the text defined. Invariants: an error names its line; a parsed message's
// signals fit it; decoding a frame of the message's length gives every signal.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "device/can/transport/dbc.h"

using namespace hybridarm::device::can;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const DbcParseResult r = parseDbc(text);
  if (!r) {
    if (r.error.rfind("line ", 0) != 0) __builtin_trap();
    return 0;
  }
  CanFrame frame;
  for (std::size_t i = 0; i < 8 && i < size; ++i) frame.data[i] = data[i];
  for (const DbcMessage& m : r.dbc->messages) {
    frame.id = m.id;
    frame.flags = m.extended ? CanFrame::kExtended : 0;
    frame.dlc = m.dlc;
    const auto d = decodeFrame(*r.dbc, frame);
    if (!d || d->message != &m || d->signals.size() != m.signals.size()) __builtin_trap();
  }
  return 0;
}
