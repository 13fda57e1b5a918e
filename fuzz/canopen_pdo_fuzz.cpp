// Fuzzes the PDO decoder with the default profile's layouts (drive TPDOs, the pneumatic node's
// pressures and joint angle, and the RPDOs an emulated node decodes). Invariants: only frames of
// the layout's COB-ID and DLC decode; a decoded frame re-encodes to the same bytes; signed objects
// come back sign-extended within their width.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "canopen_fuzz_frame.h"
#include "core/profile/device_profile.h"
#include "device/can/canopen/can_bus_config.h"
#include "device/can/canopen/pdo_map.h"

using namespace hybridarm::device::can;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const CanBusConfig config = makeCanBusConfig(hybridarm::core::defaultProfile(), 1e-3);
  static const std::vector<PdoLayout> layouts = [] {
    std::vector<PdoLayout> v;
    for (const auto* n : {&config.drive, &config.pneumatic}) {
      v.insert(v.end(), n->rpdos.begin(), n->rpdos.end());
      v.insert(v.end(), n->tpdos.begin(), n->tpdos.end());
    }
    return v;
  }();
  for (std::size_t off = 0; off + fuzz::kFrameBytes <= size; off += fuzz::kFrameBytes) {
    CanFrame f = fuzz::frameAt(data + off);
    const PdoLayout& l = layouts[data[off] % layouts.size()];
    if ((data[off + 1] & 1) != 0) {  // half the time aim at the layout, so decoding is reached
      f.id = l.cob_id;
      f.flags = 0;
      f.dlc = (data[off + 2] & 1) != 0 ? l.dlc : f.dlc;
    }
    RawSignals v{};
    if (!decodePdo(l, f, v)) continue;
    if (f.id != l.cob_id || f.dlc != l.dlc) __builtin_trap();
    const CanFrame g = encodePdo(l, v);
    for (std::uint8_t i = 0; i < l.dlc; ++i) {
      if (g.data[i] != f.data[i]) __builtin_trap();
    }
    for (std::uint8_t k = 0; k < l.count; ++k) {
      const PdoSlot& s = l.slots[k];
      const std::int64_t x = v[static_cast<std::size_t>(s.signal)];
      const unsigned bits = 8U * s.bytes;
      const std::int64_t lo = s.is_signed ? -(std::int64_t{1} << (bits - 1)) : 0;
      const std::int64_t hi =
          s.is_signed ? (std::int64_t{1} << (bits - 1)) - 1 : (std::int64_t{1} << bits) - 1;
      if (x < lo || x > hi) __builtin_trap();
    }
  }
  return 0;
}
