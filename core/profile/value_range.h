#pragma once
/// An allowed interval for a configuration value and its wording in error messages, shared by the
/// validators of the profile, the simulation and the controller. Not real-time (formats strings).

#include <cmath>
#include <sstream>
#include <string>

namespace hybridarm::core {

/// A number as error messages print it: up to 10 significant digits, no trailing zeros.
inline std::string formatNumber(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

/// [lo, hi], with either end open; open ends print as ( ). A non-finite value is never inside.
struct ValueRange {
  double lo;
  double hi;
  bool lo_open = false;
  bool hi_open = false;
  [[nodiscard]] bool contains(double v) const {
    return std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  [[nodiscard]] std::string describe() const {
    return (lo_open ? "(" : "[") + formatNumber(lo) + ", " + formatNumber(hi) +
           (hi_open ? ")" : "]");
  }
};

}  // namespace hybridarm::core
