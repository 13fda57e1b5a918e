// Fuzzes the DBC signal decoder with arbitrary frames against a fixed DBC holding every signal
// shape we support: intel and motorola, signed and unsigned, 1 to 64 bits, scaled and offset.
// Invariants: a frame of the right length decodes every signal; a signed value fits its width.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "device/can/transport/dbc.h"

using namespace hybridarm::device::can;

namespace {

constexpr const char* kDbc = R"(VERSION ""
BU_: A B
BO_ 385 Mixed: 8 A
 SG_ U1 : 0|1@1+ (1,0) [0|1] "" B
 SG_ S7 : 1|7@1- (0.5,-3) [0|0] "x" B
 SG_ S12 : 8|12@1- (0.25,-100) [-612|411.75] "kPa" B
 SG_ U20 : 20|20@1+ (1,0) [0|0] "" B
 SG_ M16 : 47|16@0- (0.001,0) [0|0] "" B
 SG_ M9 : 50|9@0+ (1,0) [0|0] "" B
BO_ 2147483904 Wide: 8 B
 SG_ U64 : 0|64@1+ (1,0) [0|0] "" A
BO_ 386 Wide2: 8 B
 SG_ S64 : 0|64@1- (1,0) [0|0] "" A
BO_ 387 Moto64: 8 B
 SG_ M64 : 7|64@0+ (1,0) [0|0] "" A
)";

const Dbc& dbc() {
  static const Dbc parsed = [] {
    DbcParseResult r = parseDbc(kDbc);
    if (!r) __builtin_trap();
    return *r.dbc;
  }();
  return parsed;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  CanFrame frame;
  const DbcMessage& m = dbc().messages[data[0] % dbc().messages.size()];
  frame.id = m.id;
  frame.flags = m.extended ? CanFrame::kExtended : 0;
  frame.dlc = static_cast<std::uint8_t>(size - 1 < 8 ? size - 1 : 8);
  std::memcpy(frame.data.data(), data + 1, frame.dlc);
  const auto d = decodeFrame(dbc(), frame);
  if (!d) __builtin_trap();
  if (frame.dlc < m.dlc) {
    if (!d->signals.empty() || d->error.empty()) __builtin_trap();
    return 0;
  }
  if (d->signals.size() != m.signals.size()) __builtin_trap();
  for (std::size_t i = 0; i < m.signals.size(); ++i) {
    const DbcSignal& s = m.signals[i];
    const DecodedSignal& v = d->signals[i];
    if (s.length < 64 && (v.raw >> s.length) != 0) __builtin_trap();
    if (s.is_signed && s.length < 64) {
      const std::int64_t lim = std::int64_t{1} << (s.length - 1);
      if (v.value < -lim || v.value >= lim) __builtin_trap();
    }
  }
  return 0;
}
