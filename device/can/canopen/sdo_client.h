#pragma once
/// An SDO client (CiA 301 7.2.4): expedited and segmented download and upload to one node over a
/// BusLink, one transfer at a time, with a timeout per request and the abort codes. For start-up
/// configuration, not the real-time path: it allocates and blocks (up to the timeout per frame).

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "device/can/canopen/bus_link.h"
#include "device/can/canopen/canopen_codec.h"

namespace hybridarm::device::can {

enum class SdoStatus : std::uint8_t { kOk, kAbort, kTimeout, kProtocolError, kIoError };

struct SdoResult {
  SdoStatus status = SdoStatus::kOk;
  std::uint32_t abort_code = 0;  ///< kAbort: the server's; kTimeout/kProtocolError: the one we sent
  std::string detail;            ///< what went wrong, for kProtocolError
  [[nodiscard]] bool ok() const noexcept { return status == SdoStatus::kOk; }
  /// "SDO abort 0x06090030 (invalid value for parameter (download only))", "SDO timeout after 100
  /// ms", ...
  [[nodiscard]] std::string message() const;
};

class SdoClient {
 public:
  SdoClient(BusLink& link, std::uint8_t node_id, std::int64_t timeout_ns)
      : link_(link), node_id_(node_id), timeout_ns_(timeout_ns) {}

  /// Expedited for up to 4 bytes, segmented above.
  SdoResult download(std::uint16_t index, std::uint8_t sub, std::span<const std::uint8_t> data);
  SdoResult upload(std::uint16_t index, std::uint8_t sub, std::vector<std::uint8_t>& out);

  SdoResult writeU8(std::uint16_t index, std::uint8_t sub, std::uint8_t v);
  SdoResult writeU16(std::uint16_t index, std::uint8_t sub, std::uint16_t v);
  SdoResult writeU32(std::uint16_t index, std::uint8_t sub, std::uint32_t v);
  /// Reads an unsigned value of 1..4 bytes; a longer answer is a protocol error.
  SdoResult readU32(std::uint16_t index, std::uint8_t sub, std::uint32_t& v);

 private:
  SdoResult exchange(const SdoMessage& request, SdoMessage& response);
  SdoResult abortWith(std::uint16_t index, std::uint8_t sub, std::uint32_t code, SdoStatus status,
                      std::string detail);

  BusLink& link_;
  std::uint8_t node_id_;
  std::int64_t timeout_ns_;
};

}  // namespace hybridarm::device::can
