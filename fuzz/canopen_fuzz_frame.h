#pragma once
// Frames from fuzzer bytes for the CANopen fuzzers: 12 bytes each, [id lo, id hi, dlc, flags,
// data 0..7]; the id is masked to 11 bits (29 with the extended flag), dlc taken modulo 9 (a
// decoder never sees dlc > 8: the transport refuses such frames), flags to the three known bits.
#include <cstddef>
#include <cstdint>

#include "device/can/transport/can_channel.h"

namespace hybridarm::device::can::fuzz {

inline constexpr std::size_t kFrameBytes = 12;

inline CanFrame frameAt(const std::uint8_t* p) {
  CanFrame f;
  f.flags = static_cast<std::uint8_t>(p[3] & 0x7);
  const std::uint32_t id =
      static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8);
  f.id = (f.flags & CanFrame::kExtended) != 0
             ? (id | (static_cast<std::uint32_t>(p[4]) << 16)) & 0x1FFFFFFF
             : id & 0x7FF;
  f.dlc = static_cast<std::uint8_t>(p[2] % 9);
  for (int i = 0; i < 8; ++i) f.data[static_cast<std::size_t>(i)] = p[4 + i];
  return f;
}

}  // namespace hybridarm::device::can::fuzz
