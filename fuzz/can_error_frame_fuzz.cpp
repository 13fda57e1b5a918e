// Fuzzes the kernel frame codec and the error-frame decoder with arbitrary 16-byte struct
// can_frame images (what a socket can hand us). Invariants: decoding never reads past the frame,
// a decoded frame encodes back and decodes to itself, every error frame gets a description.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "device/can/transport/can_error.h"
#include "device/can/transport/socketcan_channel.h"

using namespace hybridarm::device::can;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  unsigned char raw[16] = {};
  std::memcpy(raw, data, size < sizeof(raw) ? size : sizeof(raw));
  CanFrame frame;
  if (!decodeKernelFrame(raw, frame)) return 0;
  unsigned char again[16];
  if (!encodeKernelFrame(frame, again)) __builtin_trap();
  CanFrame twice;
  if (!decodeKernelFrame(again, twice)) __builtin_trap();
  if (twice.id != frame.id || twice.flags != frame.flags || twice.dlc != frame.dlc ||
      twice.data != frame.data) {
    __builtin_trap();
  }
  if (auto e = decodeCanError(frame)) {
    if (describe(*e).empty() || !e->has(e->kind)) __builtin_trap();
    (void)toString(e->kind);
    (void)toString(e->severity);
  } else if ((frame.flags & CanFrame::kError) != 0) {
    __builtin_trap();
  }
  return 0;
}
