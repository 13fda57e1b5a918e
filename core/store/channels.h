#pragma once
/// The recorded channels, defined once: every field of a TelemetrySample is a channel with a
/// name, a unit, a storage type and its place in the struct. Sample-wide channels are named as
/// listed ("loop_time"); per-joint ones get the joint's name ("J2.q", "J2.truth.Qh"). Every value
/// is kept as a 64-bit word: a double's bit pattern (f8), or an integer, bool or enum widened
/// (i8 sign-extended, u8 zero-extended), so a channel round-trips bit-exact. Units are SI as in
/// core/plant/plant.h with pressures in kPa gauge; "-" marks counts, flags and codes, "1" ratios.
/// The table of names and units is in docs/storage.md.
/// Thread: immutable tables, any thread; the extractors are real-time safe. makeSessionChannels
/// throws StoreError (kInvalidArgument).

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/rt/telemetry_sample.h"

namespace hybridarm::core {

static_assert(std::endian::native == std::endian::little, "the sample words are little-endian");

enum class ChannelType : std::uint8_t {
  kF64,  ///< IEEE 754 double, stored as its bit pattern ("f8")
  kI64,  ///< signed integer ("i8")
  kU64,  ///< unsigned integer, bool or enum ("u8")
};

/// "f8", "i8", "u8": numpy's dtype codes, as stored in session_channel.dtype.
[[nodiscard]] std::string_view dtypeName(ChannelType type) noexcept;
[[nodiscard]] bool parseDtype(std::string_view text, ChannelType& out) noexcept;

struct ChannelDef {
  std::string_view name;
  std::string_view unit;
  ChannelType type;
  bool per_joint;
  std::size_t offset;  ///< byte offset of the field in TelemetrySample (joint 0 for per-joint)
  std::size_t stride;  ///< bytes from one joint's field to the next; 0 for sample-wide
  std::uint8_t size;   ///< the field's size in the struct: 1, 2, 4 or 8 bytes
  std::string_view description;
};

/// Every channel, sample-wide ones first, then the per-joint ones in a fixed order.
[[nodiscard]] std::span<const ChannelDef> channelDefinitions() noexcept;

/// The sample-wide channel holding TelemetrySample::loop_time_ns, the time axis of reviews.
inline constexpr std::string_view kTimeChannel = "loop_time";

/// Where one channel's field lies in a TelemetrySample: what readWord() and writeWord() need.
struct FieldRef {
  std::uint32_t offset = 0;  ///< byte offset in TelemetrySample
  std::uint8_t size = 0;     ///< 1, 2, 4 or 8 bytes
  ChannelType type = ChannelType::kF64;
};

/// One channel of a session: a definition applied to one joint (or to the sample).
struct SessionChannel {
  int index = 0;     ///< session_channel.channel_index
  std::string name;  ///< full name, e.g. "J2.q"
  std::string unit;
  ChannelType type = ChannelType::kF64;
  std::string description;
  bool known = false;  ///< this build knows where the channel lives in a TelemetrySample
  FieldRef field;      ///< valid when known
};

/// The channels of a session that records `joint_names` (joint i of the plant is named
/// joint_names[i]). Throws StoreError kInvalidArgument for more than kMaxJoints joints, an empty
/// or duplicate name, or a name with '.' or ','.
[[nodiscard]] std::vector<SessionChannel> makeSessionChannels(
    std::span<const std::string> joint_names);

/// Binds channels read from a database to this build's definitions (sets known/offset/size).
void bindKnownChannels(std::vector<SessionChannel>& channels,
                       std::span<const std::string> joint_names);

/// The channel's field as a word. Real-time safe.
[[nodiscard]] inline std::uint64_t readWord(const TelemetrySample& s, const FieldRef& c) noexcept {
  const unsigned char* field = reinterpret_cast<const unsigned char*>(&s) + c.offset;
  // Fixed-size copies compile to single loads; a variable-size memcpy would be a library call.
  switch (c.size) {
    case 8: {
      std::uint64_t v = 0;
      std::memcpy(&v, field, 8);
      return v;
    }
    case 4: {
      std::uint32_t v = 0;
      std::memcpy(&v, field, 4);
      return c.type == ChannelType::kI64 ? static_cast<std::uint64_t>(static_cast<std::int64_t>(
                                               static_cast<std::int32_t>(v)))
                                         : v;
    }
    case 2: {
      std::uint16_t v = 0;
      std::memcpy(&v, field, 2);
      return c.type == ChannelType::kI64 ? static_cast<std::uint64_t>(static_cast<std::int64_t>(
                                               static_cast<std::int16_t>(v)))
                                         : v;
    }
    default: {
      std::uint8_t v = 0;
      std::memcpy(&v, field, 1);
      return c.type == ChannelType::kI64 ? static_cast<std::uint64_t>(static_cast<std::int64_t>(
                                               static_cast<std::int8_t>(v)))
                                         : v;
    }
  }
}

/// Writes a word back into the channel's field (its low `size` bytes).
inline void writeWord(TelemetrySample& s, const FieldRef& c, std::uint64_t word) noexcept {
  unsigned char* field = reinterpret_cast<unsigned char*>(&s) + c.offset;
  switch (c.size) {
    case 8:
      std::memcpy(field, &word, 8);
      break;
    case 4: {
      const auto v = static_cast<std::uint32_t>(word);
      std::memcpy(field, &v, 4);
      break;
    }
    case 2: {
      const auto v = static_cast<std::uint16_t>(word);
      std::memcpy(field, &v, 2);
      break;
    }
    default: {
      const auto v = static_cast<std::uint8_t>(word);
      std::memcpy(field, &v, 1);
      break;
    }
  }
}

/// A word as a number for plots and CSV (exact for f8; integers above 2^53 round).
[[nodiscard]] inline double wordToDouble(ChannelType type, std::uint64_t word) noexcept {
  switch (type) {
    case ChannelType::kF64:
      return std::bit_cast<double>(word);
    case ChannelType::kI64:
      return static_cast<double>(static_cast<std::int64_t>(word));
    case ChannelType::kU64:
      return static_cast<double>(word);
  }
  return 0.0;
}

}  // namespace hybridarm::core
