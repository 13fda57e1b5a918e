#pragma once
/// Deterministic telemetry for the store's tests, benchmarks and kill-test child (not shipped).
/// SyntheticTelemetry shapes a session of the simulated J2 exoskeleton the way device/sim and
/// the controller fill a TelemetrySample: an angle encoder quantised to 2 pi / 2^17, pressure
/// sensors with 0.3 kPa noise quantised to 0.25 kPa, drive values in the drive's units (torque
/// in 1/1000 of 0.128 N m, velocity in rpm), smooth simulation truth, controller outputs and
/// valve commands computed from the noisy readings, and a wake latency with jitter. sample(i)
/// is a pure function of (options, i): a test regenerates any sample to compare bit for bit.
/// randomSample() fills every field with random bits instead (NaN payloads included).
/// Thread: const methods, any thread; no allocation, no throw.

#include <cstddef>
#include <cstdint>
#include <random>

#include "core/rt/telemetry_sample.h"

namespace hybridarm::core::testing {

struct SyntheticOptions {
  double rate_hz = 1000.0;
  std::size_t joints = 1;  ///< 1..kMaxJoints
  bool truth = true;       ///< a simulated plant: truth_valid and the truth channels filled
  std::uint64_t seed = 1;
};

class SyntheticTelemetry {
 public:
  explicit SyntheticTelemetry(const SyntheticOptions& options = {}) noexcept : options_(options) {}
  [[nodiscard]] TelemetrySample sample(std::uint64_t cycle) const noexcept;
  [[nodiscard]] const SyntheticOptions& options() const noexcept { return options_; }

 private:
  [[nodiscard]] double noise(std::uint64_t cycle, std::uint64_t stream) const noexcept;
  /// Joint j of sample(cycle), at the wandering time t [s].
  void fillJoint(TelemetrySample& s, std::size_t j, std::uint64_t cycle, double t) const noexcept;
  SyntheticOptions options_;
};

/// Every field of joints [0, joints) and every sample-wide field random; bools 0/1, enums valid.
TelemetrySample randomSample(std::mt19937_64& rng, std::size_t joints) noexcept;

}  // namespace hybridarm::core::testing
