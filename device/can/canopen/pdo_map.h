#pragma once
/// The process data objects the CAN plant exchanges, and PDO layouts built from the profile's
/// mappings (CiA 301 7.4.7: objects packed little-endian in mapping order). A `Signal` is one
/// mapped object as a raw integer in the object's own unit; scaling to SI happens in can_plant.cpp.
/// Thread and real-time safety: encodePdo()/decodePdo() are noexcept and allocate nothing;
/// makeLayout() is set-up code and throws core::ProfileError naming the field.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/profile/can_profile.h"
#include "device/can/transport/can_channel.h"

namespace hybridarm::device::can {

enum class Signal : std::uint8_t {
  kControlword,     ///< drive 0x6040:00 u16 (CiA 402)
  kTargetTorque,    ///< drive 0x6071:00 i16, thousandths of the rated torque 0x6076
  kStatusword,      ///< drive 0x6041:00 u16
  kTorqueActual,    ///< drive 0x6077:00 i16, thousandths of 0x6076
  kVelocityActual,  ///< drive 0x606C:00 i32, in the unit of 0x60A9 (set to 0.001 rpm at start-up)
  kPositionActual,  ///< drive 0x6064:00 i32, motor encoder increments
  kErrorCode,       ///< drive 0x603F:00 u16, the EPOS4's present error code
  kInletA,          ///< pneumatic 0x2000:01 u16, opening 0..10000 = 0..1
  kExhaustA,        ///< pneumatic 0x2000:02 u16
  kInletB,          ///< pneumatic 0x2000:03 u16
  kExhaustB,        ///< pneumatic 0x2000:04 u16
  kPressureA,       ///< pneumatic 0x2100:01 i16, 0.05 kPa gauge
  kPressureB,       ///< pneumatic 0x2100:02 i16, 0.05 kPa gauge
  kJointAngle,      ///< pneumatic 0x2100:03 i32, joint encoder counts, 2^17 per turn
  kSafetyInputs,    ///< pneumatic 0x2100:04 u8, bit 0: the e-stop circuit is open (#16)
  kCount,
};
inline constexpr std::size_t kSignalCount = static_cast<std::size_t>(Signal::kCount);

enum class NodeRole : std::uint8_t { kDrive, kPneumatic };
enum class PdoDirection : std::uint8_t { kRpdo, kTpdo };  ///< seen from the node

/// One object the plant knows, with where it belongs.
struct ObjectInfo {
  std::uint16_t index;
  std::uint8_t subindex;
  std::uint8_t bits;
  bool is_signed;
  Signal signal;
  NodeRole node;
  PdoDirection direction;
  bool required;
  std::string_view name;
};

/// The known objects (drive and pneumatic node), nullptr when (index, sub) is not one of them.
[[nodiscard]] const ObjectInfo* findObject(std::uint16_t index, std::uint8_t subindex) noexcept;
[[nodiscard]] const ObjectInfo& objectOf(Signal s) noexcept;

/// Raw values of every signal, indexed by Signal.
using RawSignals = std::array<std::int64_t, kSignalCount>;

struct PdoSlot {
  Signal signal = Signal::kCount;
  std::uint8_t offset = 0;  ///< byte offset in the frame
  std::uint8_t bytes = 0;
  bool is_signed = false;
};

struct PdoLayout {
  std::uint32_t cob_id = 0;
  std::uint8_t dlc = 0;
  std::uint8_t count = 0;
  std::array<PdoSlot, 8> slots{};
};

/// Builds the layout of one PDO of `node`; throws core::ProfileError (field `path`) for an object
/// that is unknown, of the wrong length or direction, or belongs to the other node.
[[nodiscard]] PdoLayout makeLayout(const core::PdoProfile& pdo, NodeRole node, PdoDirection dir,
                                   const std::string& path);

[[nodiscard]] CanFrame encodePdo(const PdoLayout& layout, const RawSignals& values) noexcept;
/// Unpacks the frame's slots into `values`; false (values untouched) for a remote/error frame or a
/// DLC other than the layout's.
[[nodiscard]] bool decodePdo(const PdoLayout& layout, const CanFrame& frame,
                             RawSignals& values) noexcept;

}  // namespace hybridarm::device::can
