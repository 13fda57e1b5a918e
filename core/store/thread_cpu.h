#pragma once
/// The calling thread's CPU time [ns] (CLOCK_THREAD_CPUTIME_ID), 0 where the clock fails: what
/// the recorder's threads report of themselves. Any thread; no allocation, no throw.

#include <time.h>

#include <cstdint>

namespace hybridarm::core {

inline std::int64_t threadCpuNs() noexcept {
  timespec ts{};
  if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) != 0) return 0;
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace hybridarm::core
