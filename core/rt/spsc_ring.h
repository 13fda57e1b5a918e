#pragma once
/// A lock-free single-producer/single-consumer ring of trivially copyable items: telemetry out of
/// the real-time cycle, commands into it. Capacity is a power of two fixed at construction (the
/// only allocation); every slot is usable. push() never blocks: on a full ring it drops the new
/// item and counts it. Indices are free-running 64-bit counters on separate cache lines, published
/// with release and observed with acquire, so an item is fully written before the consumer sees it.
/// Thread: exactly one producer thread calls push(), exactly one consumer thread calls pop() and
/// popBatch(); capacity(), sizeApprox(), dropped() and pushed() from any thread. push, pop and
/// popBatch are real-time safe (no allocation, no lock, no syscall). The constructor throws
/// std::invalid_argument for a capacity that is zero or not a power of two, std::bad_alloc on OOM.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <type_traits>
#include <vector>

namespace hybridarm::core {

/// Destructive interference distance assumed for x86-64 and most ARM cores [bytes]. A constant
/// rather than std::hardware_destructive_interference_size, whose value may change between
/// compiler versions and so must not shape a header's layout.
inline constexpr std::size_t kCacheLineBytes = 64;

/// The smallest power of two >= n (1 for n = 0).
[[nodiscard]] constexpr std::size_t nextPowerOfTwo(std::size_t n) noexcept {
  std::size_t p = 1;
  while (p < n) p <<= 1U;
  return p;
}

template <typename T>
class SpscRing {
  static_assert(std::is_trivially_copyable_v<T>, "SpscRing items are copied with plain stores");
  static_assert(std::is_default_constructible_v<T>, "SpscRing preallocates its slots");
  static_assert(std::atomic<std::uint64_t>::is_always_lock_free);

 public:
  explicit SpscRing(std::size_t capacity)
      : slots_(checkedCapacity(capacity)), mask_(capacity - 1) {}

  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  /// Producer. Copies `item` in; on a full ring drops it, counts it and returns false.
  bool push(const T& item) noexcept {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head - cached_tail_ >= slots_.size()) {
      cached_tail_ = tail_.load(std::memory_order_acquire);
      if (head - cached_tail_ >= slots_.size()) {
        dropped_.store(dropped_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
        return false;
      }
    }
    slots_[static_cast<std::size_t>(head) & mask_] = item;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  /// Consumer. Moves the oldest item into `out`; false (and `out` untouched) when empty.
  bool pop(T& out) noexcept { return popBatch(std::span<T>(&out, 1)) == 1; }

  /// Consumer. Moves up to out.size() oldest items into `out`, in order; returns how many.
  std::size_t popBatch(std::span<T> out) noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (cached_head_ - tail < out.size()) cached_head_ = head_.load(std::memory_order_acquire);
    const auto count = static_cast<std::size_t>(
        std::min<std::uint64_t>(cached_head_ - tail, static_cast<std::uint64_t>(out.size())));
    for (std::size_t i = 0; i < count; ++i)
      out[i] = slots_[static_cast<std::size_t>(tail + i) & mask_];
    if (count > 0) tail_.store(tail + count, std::memory_order_release);
    return count;
  }

  /// Consumer. Hands up to `max` oldest items to `f` in place, in order, as one or two
  /// contiguous spans (where the ring wraps), then releases them; returns how many. `f` must not
  /// keep the spans; if it throws, the items stay in the ring.
  template <typename F>
  std::size_t consume(std::size_t max, F&& f) {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (cached_head_ - tail < max) cached_head_ = head_.load(std::memory_order_acquire);
    const auto count = static_cast<std::size_t>(
        std::min<std::uint64_t>(cached_head_ - tail, static_cast<std::uint64_t>(max)));
    if (count == 0) return 0;
    const std::size_t first = static_cast<std::size_t>(tail) & mask_;
    const std::size_t before_wrap = std::min(count, slots_.size() - first);
    f(std::span<const T>(slots_.data() + first, before_wrap));
    if (count > before_wrap) f(std::span<const T>(slots_.data(), count - before_wrap));
    tail_.store(tail + count, std::memory_order_release);
    return count;
  }

  [[nodiscard]] std::size_t capacity() const noexcept { return slots_.size(); }
  /// Items waiting; exact only when neither side is active.
  [[nodiscard]] std::size_t sizeApprox() const noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_acquire);
    const std::uint64_t head = head_.load(std::memory_order_acquire);
    return head > tail ? static_cast<std::size_t>(head - tail) : 0;
  }
  /// Items refused by push() on a full ring since construction.
  [[nodiscard]] std::uint64_t dropped() const noexcept {
    return dropped_.load(std::memory_order_relaxed);
  }
  /// Items accepted by push() since construction.
  [[nodiscard]] std::uint64_t pushed() const noexcept {
    return head_.load(std::memory_order_acquire);
  }

 private:
  static std::size_t checkedCapacity(std::size_t capacity) {
    if (capacity == 0 || (capacity & (capacity - 1)) != 0) {
      throw std::invalid_argument("SpscRing capacity must be a non-zero power of two");
    }
    return capacity;
  }

  // Producer's line: its index and its last view of the consumer's.
  alignas(kCacheLineBytes) std::atomic<std::uint64_t> head_{0};
  std::uint64_t cached_tail_ = 0;
  std::atomic<std::uint64_t> dropped_{0};
  // Consumer's line.
  alignas(kCacheLineBytes) std::atomic<std::uint64_t> tail_{0};
  std::uint64_t cached_head_ = 0;
  // Read-only after construction.
  alignas(kCacheLineBytes) std::vector<T> slots_;
  std::size_t mask_;
};

}  // namespace hybridarm::core
