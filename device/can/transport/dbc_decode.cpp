#include "device/can/transport/dbc.h"

#include <cmath>

#include "device/can/transport/can_error.h"

namespace hybridarm::device::can {
namespace {

// Bit positions of a signal, most significant first for motorola, least first for intel; false
// if one falls outside `bits`.
template <typename F>
bool forEachBit(const DbcSignal& s, std::uint32_t bits, F&& f) {
  if (s.little_endian) {
    for (std::uint32_t i = 0; i < s.length; ++i) {
      const std::uint32_t p = s.start_bit + i;
      if (p >= bits) return false;
      f(p);
    }
    return true;
  }
  std::uint32_t p = s.start_bit;
  for (std::uint32_t i = 0; i < s.length; ++i) {
    if (p >= bits) return false;
    f(p);
    // Motorola walks down a byte from bit 7 to bit 0, then on to bit 7 of the next byte.
    p = (p % 8 == 0) ? p + 15 : p - 1;
  }
  return true;
}

std::int64_t signExtend(std::uint64_t raw, std::uint32_t length) {
  if (length >= 64) return static_cast<std::int64_t>(raw);
  const std::uint64_t sign = 1ULL << (length - 1);
  // (raw ^ sign) - sign: two's complement of `length` bits without shifting into the sign bit.
  return static_cast<std::int64_t>(raw ^ sign) - static_cast<std::int64_t>(sign);
}

}  // namespace

bool signalFits(const DbcSignal& signal, std::uint32_t bits) noexcept {
  return forEachBit(signal, bits, [](std::uint32_t) {});
}

std::uint64_t extractSignalBits(const DbcSignal& signal, const std::uint8_t* data) noexcept {
  std::uint64_t raw = 0;
  std::uint32_t i = 0;
  forEachBit(signal, 64, [&](std::uint32_t p) {
    const std::uint64_t b = (data[p / 8] >> (p % 8)) & 1U;
    if (signal.little_endian) {
      raw |= b << i++;
    } else {
      raw = (raw << 1) | b;
    }
  });
  return raw;
}

std::optional<DecodedMessage> decodeFrame(const Dbc& dbc, const CanFrame& frame) {
  if ((frame.flags & CanFrame::kError) != 0) return std::nullopt;
  const DbcMessage* m = dbc.message(frame.id, (frame.flags & CanFrame::kExtended) != 0);
  if (m == nullptr) return std::nullopt;
  DecodedMessage out;
  out.message = m;
  if ((frame.flags & CanFrame::kRemote) != 0) {
    out.error = "remote frame: no data to decode";
    return out;
  }
  if (frame.dlc != m->dlc) {
    out.error = "the frame has " + std::to_string(frame.dlc) + " bytes, message " + m->name +
                " has " + std::to_string(m->dlc);
    if (frame.dlc < m->dlc) return out;
  }
  out.signals.reserve(m->signals.size());
  for (const DbcSignal& s : m->signals) {
    DecodedSignal d;
    d.name = s.name;
    d.unit = s.unit;
    d.raw = extractSignalBits(s, frame.data.data());
    d.value = s.is_signed ? signExtend(d.raw, s.length) : static_cast<std::int64_t>(d.raw);
    // Unsigned 64-bit raws above INT64_MAX are converted from the unsigned value.
    const double numeric = s.is_signed ? static_cast<double>(d.value) : static_cast<double>(d.raw);
    d.physical = numeric * s.factor + s.offset;
    if (s.maximum > s.minimum) d.in_range = d.physical >= s.minimum && d.physical <= s.maximum;
    for (const DbcValueName& v : s.value_names) {
      if (v.value == d.value) d.value_name = v.name;
    }
    out.signals.push_back(std::move(d));
  }
  return out;
}

DecodedLog decodeCandumpWithDbc(std::string_view log_text, const Dbc& dbc) {
  DecodedLog out;
  CandumpLogResult parsed = parseCandumpLog(log_text);
  if (!parsed.ok()) {
    out.error = "candump log " + parsed.error;
    return out;
  }
  out.records.reserve(parsed.records.size());
  for (CandumpRecord& r : parsed.records) {
    DecodedRecord d;
    if (auto e = decodeCanError(r.frame)) {
      d.message_name = "error frame";
      d.note = describe(*e);
    } else if (auto m = decodeFrame(dbc, r.frame)) {
      d.message_name = m->message->name;
      d.signals = std::move(m->signals);
      d.note = std::move(m->error);
    }
    d.record = std::move(r);
    out.records.push_back(std::move(d));
  }
  return out;
}

DecodedLog decodeCandumpWithDbc(std::string_view log_text, std::string_view dbc_text) {
  DbcParseResult dbc = parseDbc(dbc_text);
  if (!dbc) {
    DecodedLog out;
    out.error = "DBC " + dbc.error;
    return out;
  }
  return decodeCandumpWithDbc(log_text, *dbc.dbc);
}

}  // namespace hybridarm::device::can
