#pragma once
/// Counts every global operator new of the test binary that links allocation_counter.cpp (it
/// replaces operator new and delete, all forms, with malloc/free that count): the "allocates
/// nothing" tests of the real-time path. Two counts: every allocation in every thread, and those
/// made by threads while they count themselves (countThisThread), so that gtest and set-up on
/// other threads, or before arming, stay out of the verdict.
/// Link it into a binary of its own: it replaces the allocator for the whole binary.

#include <cstdint>

namespace hybridarm::test {

/// Allocations in every thread since the process started.
[[nodiscard]] std::uint64_t allocations() noexcept;
/// Allocations made by threads while they were counting themselves.
[[nodiscard]] std::uint64_t countedAllocations() noexcept;
/// Starts or stops counting the calling thread's allocations.
void countThisThread(bool on) noexcept;
[[nodiscard]] bool thisThreadCounted() noexcept;

/// Counts the calling thread's allocations while alive.
class AllocationWindow {
 public:
  AllocationWindow() noexcept : start_(countedAllocations()) { countThisThread(true); }
  ~AllocationWindow() { countThisThread(false); }
  AllocationWindow(const AllocationWindow&) = delete;
  AllocationWindow& operator=(const AllocationWindow&) = delete;
  [[nodiscard]] std::uint64_t count() const noexcept { return countedAllocations() - start_; }

 private:
  std::uint64_t start_;
};

}  // namespace hybridarm::test
