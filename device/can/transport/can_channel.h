#pragma once
/// One CAN bus as the CANopen master and the emulated nodes see it: classic CAN 2.0 frames in and
/// out, with bounded waits. Implementations: SocketCanChannel (a CAN_RAW socket on a kernel
/// interface, or one end of a socketpair carrying the same `struct can_frame` bytes).
/// Thread: one thread per channel end; send() and receive() never allocate and never block beyond
/// the given timeout. A full transmit queue is reported, never waited on.

#include <array>
#include <chrono>
#include <cstdint>
#include <string_view>

namespace hybridarm::device::can {

/// A classic CAN frame. `id` holds the 11-bit (or 29-bit with kExtended) identifier without flags;
/// for an error frame (kError) it holds the kernel's CAN_ERR_* class bits.
struct CanFrame {
  static constexpr std::uint8_t kExtended = 0x1;  ///< 29-bit identifier
  static constexpr std::uint8_t kRemote = 0x2;    ///< remote transmission request
  static constexpr std::uint8_t kError = 0x4;     ///< error frame reported by the controller

  std::uint32_t id = 0;
  std::uint8_t dlc = 0;  ///< 0..8
  std::uint8_t flags = 0;
  std::array<std::uint8_t, 8> data{};
  std::int64_t timestamp_ns = 0;  ///< receive time (kernel timestamp where available), 0 on send
};

enum class CanSendResult : std::uint8_t {
  kOk,
  kQueueFull,  ///< ENOBUFS / EAGAIN: the frame was not sent; counted, the caller decides
  kError,      ///< the interface is down or the socket failed
};

enum class CanReceiveResult : std::uint8_t {
  kFrame,    ///< `out` holds a frame (possibly an error frame)
  kTimeout,  ///< nothing arrived within the timeout
  kError,    ///< the socket failed
};

struct CanChannelCounters {
  std::uint64_t frames_sent = 0;
  std::uint64_t frames_received = 0;
  std::uint64_t tx_queue_full = 0;
  std::uint64_t error_frames = 0;
  std::uint64_t io_errors = 0;
};

class CanChannel {
 public:
  CanChannel() = default;
  CanChannel(const CanChannel&) = delete;
  CanChannel& operator=(const CanChannel&) = delete;
  virtual ~CanChannel() = default;

  [[nodiscard]] virtual std::string_view name() const noexcept = 0;
  virtual CanSendResult send(const CanFrame& frame) noexcept = 0;
  /// Waits at most `timeout` (zero: poll) for one frame.
  virtual CanReceiveResult receive(CanFrame& out, std::chrono::nanoseconds timeout) noexcept = 0;
  [[nodiscard]] virtual CanChannelCounters counters() const noexcept = 0;
};

}  // namespace hybridarm::device::can
