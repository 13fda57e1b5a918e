#include "device/can/canopen/pdo_map.h"

#include <cstdio>

#include "core/profile/device_profile.h"

namespace hybridarm::device::can {
namespace {

using D = PdoDirection;
using N = NodeRole;
using S = Signal;

// Drive objects: CiA 402 (0x6040, 0x6041, 0x6064, 0x606C, 0x6071, 0x6077) and EPOS4 0x603F.
// Pneumatic node objects: ours (docs/can-protocol.md), in the manufacturer-specific area 0x2000+.
constexpr std::array<ObjectInfo, kSignalCount> kObjects{{
    {0x6040, 0x00, 16, false, S::kControlword, N::kDrive, D::kRpdo, true, "controlword"},
    {0x6071, 0x00, 16, true, S::kTargetTorque, N::kDrive, D::kRpdo, true, "target torque"},
    {0x6041, 0x00, 16, false, S::kStatusword, N::kDrive, D::kTpdo, true, "statusword"},
    {0x6077, 0x00, 16, true, S::kTorqueActual, N::kDrive, D::kTpdo, true, "torque actual value"},
    {0x606C, 0x00, 32, true, S::kVelocityActual, N::kDrive, D::kTpdo, true,
     "velocity actual value"},
    {0x6064, 0x00, 32, true, S::kPositionActual, N::kDrive, D::kTpdo, false,
     "position actual value"},
    {0x603F, 0x00, 16, false, S::kErrorCode, N::kDrive, D::kTpdo, false, "error code"},
    {0x2000, 0x01, 16, false, S::kInletA, N::kPneumatic, D::kRpdo, true, "inlet valve a"},
    {0x2000, 0x02, 16, false, S::kExhaustA, N::kPneumatic, D::kRpdo, true, "exhaust valve a"},
    {0x2000, 0x03, 16, false, S::kInletB, N::kPneumatic, D::kRpdo, true, "inlet valve b"},
    {0x2000, 0x04, 16, false, S::kExhaustB, N::kPneumatic, D::kRpdo, true, "exhaust valve b"},
    {0x2100, 0x01, 16, true, S::kPressureA, N::kPneumatic, D::kTpdo, true, "pressure a"},
    {0x2100, 0x02, 16, true, S::kPressureB, N::kPneumatic, D::kTpdo, true, "pressure b"},
    {0x2100, 0x03, 32, true, S::kJointAngle, N::kPneumatic, D::kTpdo, true, "joint angle"},
    {0x2100, 0x04, 8, false, S::kSafetyInputs, N::kPneumatic, D::kTpdo, false, "safety inputs"},
}};

std::string hexObject(std::uint16_t index, std::uint8_t sub) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%04X:%02X", index, sub);
  return b;
}

}  // namespace

const ObjectInfo* findObject(std::uint16_t index, std::uint8_t subindex) noexcept {
  for (const auto& o : kObjects) {
    if (o.index == index && o.subindex == subindex) return &o;
  }
  return nullptr;
}

const ObjectInfo& objectOf(Signal s) noexcept { return kObjects[static_cast<std::size_t>(s)]; }

PdoLayout makeLayout(const core::PdoProfile& pdo, NodeRole node, PdoDirection dir,
                     const std::string& path) {
  PdoLayout l;
  l.cob_id = pdo.cob_id;
  std::uint8_t offset = 0;
  for (std::size_t i = 0; i < pdo.entries.size(); ++i) {
    const auto& e = pdo.entries[i];
    const std::string field = path + ".objects[" + std::to_string(i) + "]";
    const ObjectInfo* o = findObject(e.index, e.subindex);
    const std::string what = hexObject(e.index, e.subindex);
    if (o == nullptr)
      throw core::ProfileError(field,
                               field + ": object " + what + " is not one the CAN plant knows");
    if (o->node != node) {
      throw core::ProfileError(
          field, field + ": object " + what + " (" + std::string(o->name) + ") belongs to the " +
                     (o->node == NodeRole::kDrive ? "drive" : "pneumatic node"));
    }
    if (o->direction != dir) {
      throw core::ProfileError(
          field, field + ": object " + what + " (" + std::string(o->name) + ") cannot be in a " +
                     (dir == PdoDirection::kRpdo ? "RPDO" : "TPDO") + ", it goes the other way");
    }
    if (o->bits != e.bits) {
      throw core::ProfileError(field, field + ": object " + what + " (" + std::string(o->name) +
                                          ") has " + std::to_string(o->bits) +
                                          " bits, the profile maps " + std::to_string(e.bits));
    }
    const auto bytes = static_cast<std::uint8_t>(e.bits / 8);
    l.slots[l.count++] = PdoSlot{o->signal, offset, bytes, o->is_signed};
    offset = static_cast<std::uint8_t>(offset + bytes);
  }
  l.dlc = offset;
  return l;
}

CanFrame encodePdo(const PdoLayout& layout, const RawSignals& values) noexcept {
  CanFrame f;
  f.id = layout.cob_id;
  f.dlc = layout.dlc;
  for (std::uint8_t i = 0; i < layout.count; ++i) {
    const PdoSlot& s = layout.slots[i];
    const auto v = static_cast<std::uint64_t>(values[static_cast<std::size_t>(s.signal)]);
    for (std::uint8_t b = 0; b < s.bytes; ++b) {
      f.data[s.offset + b] = static_cast<std::uint8_t>((v >> (8 * b)) & 0xFF);
    }
  }
  return f;
}

bool decodePdo(const PdoLayout& layout, const CanFrame& f, RawSignals& values) noexcept {
  if ((f.flags & (CanFrame::kError | CanFrame::kRemote | CanFrame::kExtended)) != 0) return false;
  if (f.id != layout.cob_id || f.dlc != layout.dlc) return false;
  for (std::uint8_t i = 0; i < layout.count; ++i) {
    const PdoSlot& s = layout.slots[i];
    std::uint64_t v = 0;
    for (std::uint8_t b = 0; b < s.bytes; ++b)
      v |= static_cast<std::uint64_t>(f.data[s.offset + b]) << (8 * b);
    std::int64_t out = static_cast<std::int64_t>(v);
    if (s.is_signed) {
      const unsigned bits = 8U * s.bytes;
      const std::uint64_t sign = 1ULL << (bits - 1);
      out = static_cast<std::int64_t>((v ^ sign) - sign);
    }
    values[static_cast<std::size_t>(s.signal)] = out;
  }
  return true;
}

}  // namespace hybridarm::device::can
