#pragma once
/// The exoskeletons the GUI can drive, as one ui::DeviceConnector. Each session gets:
/// - kSimulated: a fresh SimulatedPlant (device/sim) with the chosen patient, started at the
///   session's centre q0 with the bundles at the pressures that balance the load there (as a
///   therapist leaves the device before Start);
/// - kEmulatedCan: the same simulation behind the emulated CANopen nodes, driven through the
///   CAN master over a socketpair (device/can/emulation): every exchange crosses the bus;
/// - kCan: the real exoskeleton on the profile's SocketCAN interface (device/can/canopen).
/// Then a TherapyHandler with the profile's default safety limits and their ControlFacade on the
/// real-time clock at the plant's rate. Not real-time itself; connect() throws a std::exception
/// whose what() a therapist can act on: a profile without J2, settings the handler refuses, an
/// interface that cannot be opened (on a kernel without SocketCAN the transport says so), a
/// start-up that failed.

#include <memory>

#include "ui/device_connector.h"

namespace hybridarm::app {

class PlantConnector final : public ui::DeviceConnector {
 public:
  /// `realtime`: the loop sleeps to its 1 kHz grid (the application); false: the simulated clock
  /// runs as fast as it can (never used by the GUI, kept for completeness of the wiring).
  explicit PlantConnector(bool realtime = true) : realtime_(realtime) {}

  [[nodiscard]] std::unique_ptr<ui::DeviceLink> connect(const core::DeviceProfile& profile,
                                                        const ui::DeviceRequest& request) override;

 private:
  bool realtime_;
};

}  // namespace hybridarm::app
