#include "device/sim/valve_flow.h"

#include <cmath>

namespace hybridarm::device {

Iso6358Orifice::Iso6358Orifice(const ValveParams& valve, double laminar_ratio, double temperature_k)
    : choked_kg_s_pa_(valve.sonic_conductance_dm3_per_s_bar * kDm3PerSBarToM3PerSPa *
                      kAnrDensityKgM3 * std::sqrt(kAnrTemperatureK / temperature_k)),
      b_(valve.critical_pressure_ratio),
      laminar_ratio_(laminar_ratio) {
  const double u = (laminar_ratio_ - b_) / (1.0 - b_);
  laminar_slope_ = std::sqrt(1.0 - u * u) / (1.0 - laminar_ratio_);
}

}  // namespace hybridarm::device
