#include "device/can/transport/bus_load.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

namespace hybridarm::device::can {
namespace {

void check(std::span<const PeriodicCanFrame> frames, double bitrate_bps) {
  if (!std::isfinite(bitrate_bps) || bitrate_bps <= 0.0) {
    throw std::invalid_argument("bus load: the bitrate must be a positive number of bit/s");
  }
  for (const PeriodicCanFrame& f : frames) {
    const std::string name = f.name.empty() ? std::string("a frame") : "frame '" + f.name + "'";
    if (f.dlc > 8) {
      throw std::invalid_argument("bus load: " + name + " has dlc " + std::to_string(f.dlc) +
                                  ", more than classic CAN's 8 bytes");
    }
    if (!std::isfinite(f.rate_hz) || f.rate_hz < 0.0) {
      throw std::invalid_argument("bus load: " + name + " has a negative or non-finite rate");
    }
  }
}

double bitsPerSecond(const PeriodicCanFrame& f, BitStuffing stuffing) {
  return canFrameBits(f.dlc, f.extended, f.remote, stuffing) * f.rate_hz;
}

}  // namespace

double busLoad(std::span<const PeriodicCanFrame> frames, double bitrate_bps, BitStuffing stuffing) {
  check(frames, bitrate_bps);
  double bits = 0.0;
  for (const PeriodicCanFrame& f : frames) bits += bitsPerSecond(f, stuffing);
  return bits / bitrate_bps;
}

std::string describeBusLoad(std::span<const PeriodicCanFrame> frames, double bitrate_bps,
                            BitStuffing stuffing) {
  const double load = busLoad(frames, bitrate_bps, stuffing);
  char head[128];
  std::snprintf(head, sizeof(head), "bus load %.1f %% of %.0f kbit/s (limit %.0f %%)", load * 100.0,
                bitrate_bps / 1000.0, kBusLoadLimit * 100.0);
  std::string out = head;
  std::vector<const PeriodicCanFrame*> order;
  for (const PeriodicCanFrame& f : frames) order.push_back(&f);
  std::sort(order.begin(), order.end(), [&](const auto* a, const auto* b) {
    return bitsPerSecond(*a, stuffing) > bitsPerSecond(*b, stuffing);
  });
  const std::size_t shown = std::min<std::size_t>(3, order.size());
  for (std::size_t i = 0; i < shown; ++i) {
    char part[160];
    std::snprintf(part, sizeof(part), "%s %s %.1f %%", i == 0 ? ";" : ",",
                  order[i]->name.empty() ? "(unnamed)" : order[i]->name.c_str(),
                  100.0 * bitsPerSecond(*order[i], stuffing) / bitrate_bps);
    out += part;
  }
  return out;
}

}  // namespace hybridarm::device::can
