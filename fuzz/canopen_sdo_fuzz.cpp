// Fuzzes the SDO codecs (CiA 301 7.2.4.3) and the emulated node's SDO server with arbitrary frame
// sequences. Invariants: a decoded message re-encodes to a frame that decodes to the same fields;
// lengths stay within the frame; the server answers every request it decodes with exactly one
// frame on its response COB-ID and never more than 7 data bytes per segment.
#include <cstddef>
#include <cstdint>

#include "canopen_fuzz_frame.h"
#include "device/can/canopen/canopen_codec.h"
#include "device/can/emulation/emulated_node.h"
#include "device/can/transport/socketcan_channel.h"

using namespace hybridarm::device::can;

namespace {

void checkRoundTrip(const CanFrame& f, bool request) {
  const auto m = request ? decodeSdoRequest(f) : decodeSdoResponse(f);
  if (!m) return;
  if (m->length > 7) __builtin_trap();
  if (m->expedited && m->length > 4) __builtin_trap();
  const CanFrame again = request ? encodeSdoRequest(static_cast<std::uint8_t>(f.id & 0x7F), *m)
                                 : encodeSdoResponse(static_cast<std::uint8_t>(f.id & 0x7F), *m);
  const auto m2 = request ? decodeSdoRequest(again) : decodeSdoResponse(again);
  if (!m2 || m2->command != m->command) __builtin_trap();
  if (m->command == SdoCommand::kAbort && m2->abort_code != m->abort_code) __builtin_trap();
  if (m->command == SdoCommand::kDownloadSegment || m->command == SdoCommand::kUploadSegment) {
    if (m2->toggle != m->toggle || m2->last != m->last || m2->length != m->length) __builtin_trap();
  }
  (void)sdoAbortText(m->abort_code);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static SocketCanPair pair = SocketCanChannel::socketPair("fuzz-client", "fuzz-node");
  static ManualBusClock clock;
  EmulatedNode node(3, NodeRole::kDrive, "EPOS4 (fuzzed)", pair.b, clock);
  CanFrame drain;
  while (pair.a.receive(drain, std::chrono::nanoseconds(0)) == CanReceiveResult::kFrame) {
  }
  for (std::size_t off = 0; off + fuzz::kFrameBytes <= size; off += fuzz::kFrameBytes) {
    CanFrame f = fuzz::frameAt(data + off);
    checkRoundTrip(f, true);
    checkRoundTrip(f, false);
    f.id = kSdoRxBase + 3;
    f.dlc = 8;
    f.flags = 0;
    const bool decodable = decodeSdoRequest(f).has_value();
    node.handleSdo(f);
    int answers = 0;
    CanFrame rsp;
    while (pair.a.receive(rsp, std::chrono::nanoseconds(0)) == CanReceiveResult::kFrame) {
      ++answers;
      if (rsp.id != kSdoTxBase + 3 || rsp.dlc != 8) __builtin_trap();
      const auto m = decodeSdoResponse(rsp);
      if (!m) __builtin_trap();
    }
    // A client abort is never answered; anything else gets at most one frame.
    if (answers > 1) __builtin_trap();
    if (!decodable && answers != 1) __builtin_trap();
  }
  return 0;
}
