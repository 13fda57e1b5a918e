#pragma once
/// What the CANopen master needs around a CanChannel: a clock for its timeouts and, for
/// deterministic runs, a peer it services itself. BusClock: the wall clock (SteadyBusClock) or a
/// simulation clock that advances only when told (ManualBusClock). BusPeer: emulated nodes on the
/// other end of the channel, serviced in the caller's thread after frames were sent (nullptr on a
/// real bus or with the nodes on their own thread).
/// Thread: one owner. nowNs(), advance() and BusPeer::service() are noexcept and real-time safe.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>

#include "device/can/transport/can_channel.h"

namespace hybridarm::device::can {

class BusClock {
 public:
  virtual ~BusClock() = default;
  [[nodiscard]] virtual std::int64_t nowNs() const noexcept = 0;
  /// Simulation clock: time passes by `ns`. Wall clock: nothing (time passes by itself).
  virtual void advance(std::int64_t ns) noexcept = 0;
  [[nodiscard]] virtual bool simulated() const noexcept = 0;
};

class SteadyBusClock final : public BusClock {
 public:
  [[nodiscard]] std::int64_t nowNs() const noexcept override {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }
  void advance(std::int64_t /*ns*/) noexcept override {}
  [[nodiscard]] bool simulated() const noexcept override { return false; }
};

class ManualBusClock final : public BusClock {
 public:
  [[nodiscard]] std::int64_t nowNs() const noexcept override {
    return now_ns_.load(std::memory_order_acquire);
  }
  void advance(std::int64_t ns) noexcept override {
    now_ns_.fetch_add(ns, std::memory_order_acq_rel);
  }
  [[nodiscard]] bool simulated() const noexcept override { return true; }

 private:
  std::atomic<std::int64_t> now_ns_{0};
};

class BusPeer {
 public:
  virtual ~BusPeer() = default;
  /// Handles every frame waiting for the peer and its timers at the clock's present time.
  virtual void service() noexcept = 0;
};

/// Blocking helpers for start-up (not the real-time path): wait for a frame that matches, servicing
/// the peer and, on a simulation clock, advancing time by 1 ms per empty poll.
class BusLink {
 public:
  BusLink(CanChannel& channel, BusClock& clock, BusPeer* peer)
      : channel_(channel), clock_(clock), peer_(peer) {}

  [[nodiscard]] CanChannel& channel() const noexcept { return channel_; }
  [[nodiscard]] BusClock& clock() const noexcept { return clock_; }
  [[nodiscard]] BusPeer* peer() const noexcept { return peer_; }

  /// Sends; false if the channel refused the frame. The tap sees what was sent.
  bool send(const CanFrame& frame) {
    const bool ok = channel_.send(frame) == CanSendResult::kOk;
    if (ok && tap_) tap_(frame);
    return ok;
  }

  /// Waits until `match(frame)` is true (returns true, frame in `out`) or `timeout_ns` of the
  /// link's clock passed (false). Frames that do not match go to the observer, if any.
  bool waitFor(std::int64_t timeout_ns, const std::function<bool(const CanFrame&)>& match,
               CanFrame& out);
  /// Every frame that waitFor() passes over (heartbeats, EMCY during start-up).
  void setObserver(std::function<void(const CanFrame&)> observer) {
    observer_ = std::move(observer);
  }
  /// Sees every frame sent and received through the link (e.g. a candump recorder).
  void setTap(std::function<void(const CanFrame&)> tap) { tap_ = std::move(tap); }
  /// True when the last waitFor() failed because the channel reported an error.
  [[nodiscard]] bool ioError() const noexcept { return io_error_; }

 private:
  CanChannel& channel_;
  BusClock& clock_;
  BusPeer* peer_;
  std::function<void(const CanFrame&)> observer_;
  std::function<void(const CanFrame&)> tap_;
  bool io_error_ = false;
};

}  // namespace hybridarm::device::can
