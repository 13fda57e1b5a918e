#include "core/store/store_types.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

namespace hybridarm::core {
namespace {

template <typename E, std::size_t N>
std::optional<E> parseName(const std::array<std::pair<E, std::string_view>, N>& names,
                           std::string_view text) {
  for (const auto& [value, name] : names) {
    if (name == text) return value;
  }
  return std::nullopt;
}

template <typename E, std::size_t N>
std::string_view nameOf(const std::array<std::pair<E, std::string_view>, N>& names, E value) {
  for (const auto& [v, name] : names) {
    if (v == value) return name;
  }
  return "unknown";
}

constexpr std::array<std::pair<AffectedSide, std::string_view>, 4> kSides{{
    {AffectedSide::kLeft, "left"},
    {AffectedSide::kRight, "right"},
    {AffectedSide::kBoth, "both"},
    {AffectedSide::kUnknown, "unknown"},
}};

constexpr std::array<std::pair<EndReason, std::string_view>, 4> kEndReasons{{
    {EndReason::kCompleted, "completed"},
    {EndReason::kStopped, "stopped"},
    {EndReason::kFault, "fault"},
    {EndReason::kCrashed, "crashed"},
}};

constexpr std::array<std::pair<EventKind, std::string_view>, 5> kEventKinds{{
    {EventKind::kModeSwitch, "mode_switch"},
    {EventKind::kLimitHit, "limit_hit"},
    {EventKind::kFault, "fault"},
    {EventKind::kEmergencyStop, "emergency_stop"},
    {EventKind::kNote, "note"},
}};

constexpr std::array<std::pair<Actor, std::string_view>, 4> kActors{{
    {Actor::kTherapist, "therapist"},
    {Actor::kSupervisor, "supervisor"},
    {Actor::kController, "controller"},
    {Actor::kSystem, "system"},
}};

}  // namespace

std::string_view toString(AffectedSide side) noexcept { return nameOf(kSides, side); }
std::string_view toString(EndReason reason) noexcept { return nameOf(kEndReasons, reason); }
std::string_view toString(EventKind kind) noexcept { return nameOf(kEventKinds, kind); }
std::string_view toString(Actor actor) noexcept { return nameOf(kActors, actor); }

std::optional<AffectedSide> parseAffectedSide(std::string_view text) noexcept {
  return parseName(kSides, text);
}
std::optional<EndReason> parseEndReason(std::string_view text) noexcept {
  return parseName(kEndReasons, text);
}
std::optional<EventKind> parseEventKind(std::string_view text) noexcept {
  return parseName(kEventKinds, text);
}
std::optional<Actor> parseActor(std::string_view text) noexcept { return parseName(kActors, text); }

double sessionDurationS(const SessionSummary& s) noexcept {
  if (!(s.rate_hz > 0.0)) return 0.0;
  return static_cast<double>(s.samples_written + s.samples_dropped + s.samples_lost) / s.rate_hz;
}

BucketGrid BucketGrid::spanning(std::int64_t first_ns, std::int64_t last_ns,
                                std::size_t buckets) noexcept {
  return {first_ns, (static_cast<double>(last_ns - first_ns) + 1.0) / static_cast<double>(buckets),
          buckets};
}

std::int64_t BucketGrid::lastNs() const noexcept {
  return from_ns + static_cast<std::int64_t>(std::ceil(static_cast<double>(count) * bucket_ns)) - 1;
}

std::size_t BucketGrid::indexOf(std::int64_t t_ns) const noexcept {
  if (t_ns < from_ns || t_ns > lastNs()) return count;
  return std::min(count - 1,
                  static_cast<std::size_t>(static_cast<double>(t_ns - from_ns) / bucket_ns));
}

std::int64_t BucketGrid::firstNs(std::size_t b) const noexcept {
  // Computed, then corrected by the division indexOf() does, so that both agree to the ns.
  auto t = from_ns + static_cast<std::int64_t>(std::ceil(static_cast<double>(b) * bucket_ns));
  while (t > from_ns && indexOf(t - 1) >= b && indexOf(t - 1) < count) --t;
  while (indexOf(t) < b) ++t;
  return t;
}

}  // namespace hybridarm::core
