// Fuzzes the NMT, heartbeat and EMCY decoders (CiA 301 7.2.8.3.1, 7.2.8.3.2.2, 7.2.7) and their
// texts. Invariants: what decodes re-encodes to the same bytes; texts are never empty.
#include <cstddef>
#include <cstdint>

#include "canopen_fuzz_frame.h"
#include "device/can/canopen/canopen_codec.h"

using namespace hybridarm::device::can;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  for (std::size_t off = 0; off + fuzz::kFrameBytes <= size; off += fuzz::kFrameBytes) {
    const CanFrame f = fuzz::frameAt(data + off);
    if (const auto n = decodeNmt(f)) {
      const CanFrame g = encodeNmt(n->command, n->node_id);
      if (g.id != f.id || g.dlc != f.dlc || g.data[0] != f.data[0] || g.data[1] != f.data[1])
        __builtin_trap();
      if (nmtCommandName(n->command).empty()) __builtin_trap();
    }
    if (const auto h = decodeHeartbeat(f)) {
      const CanFrame g = encodeHeartbeat(h->node_id, h->state);
      if (g.id != f.id || g.data[0] != f.data[0] || h->node_id == 0 || h->node_id > 127)
        __builtin_trap();
      if (nmtStateName(h->state) == "unknown") __builtin_trap();
    }
    if (const auto e = decodeEmcy(f)) {
      const CanFrame g = encodeEmcy(*e);
      if (g.id != f.id || g.data != f.data) __builtin_trap();
      if (emcyText(e->error_code).empty()) __builtin_trap();
      (void)errorRegisterText(e->error_register);
    }
    (void)isSync(f, 0x80);
  }
  return 0;
}
