#pragma once
/// The simulated exoskeleton as a ui::DeviceConnector: each session gets a fresh SimulatedPlant
/// (device/sim) with the chosen patient, started at the session's centre q0 with the bundles at
/// the pressures that balance the load there (as a therapist leaves the device before Start), a
/// TherapyHandler with the profile's default safety limits, and their ControlFacade on the
/// real-time clock at the plant's rate. Not real-time itself; connect() throws
/// std::invalid_argument for a profile without J2 or settings the handler refuses.

#include <memory>

#include "ui/device_connector.h"

namespace hybridarm::app {

class SimConnector final : public ui::DeviceConnector {
 public:
  /// `realtime`: the loop sleeps to its 1 kHz grid (the application); false: the simulated clock
  /// runs as fast as it can (never used by the GUI, kept for completeness of the wiring).
  explicit SimConnector(bool realtime = true) : realtime_(realtime) {}

  [[nodiscard]] std::string kind() const override { return "sim"; }
  [[nodiscard]] std::unique_ptr<ui::DeviceLink> connect(const core::DeviceProfile& profile,
                                                        const ui::DeviceRequest& request) override;

 private:
  bool realtime_;
};

}  // namespace hybridarm::app
