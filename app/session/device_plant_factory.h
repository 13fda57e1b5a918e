#pragma once
/// The exoskeletons a session can drive, as one core::PlantFactory for the GUI and the CLI:
/// - sim: a SimulatedPlant (device/sim) with the request's simulated patient, at the request's
///   start (by default the controller's starting point, the bundles at the pressures that balance
///   the load there);
/// - can-emulated: the same simulation behind the emulated CANopen nodes, driven through the CAN
///   master over a socketpair (device/can/emulation): every exchange crosses the bus;
/// - can: the real exoskeleton on the profile's SocketCAN interface (device/can/canopen).
/// Every plant runs at the profile's control period. No Qt. Thread: the session's owner.
/// open() throws std::invalid_argument (a simulation it cannot set up, named), core::ProfileError
/// (a bad "can" section) and device::can::CanStartupError (an interface that cannot be opened, a
/// start-up that failed), each with a sentence a therapist or an engineer can act on.

#include <memory>

#include "core/control/trajectory.h"
#include "core/session/plant_factory.h"
#include "device/sim/simulated_plant.h"

namespace hybridarm::app {

class DevicePlantFactory final : public core::PlantFactory {
 public:
  [[nodiscard]] std::unique_ptr<core::SessionPlant> open(
      const core::SessionRequest& request) override;
};

/// What the active simulated patient tries to do in a session (SimulatedPatient::motion's rule):
/// the given motion, else the controller's trajectory when it moves, else +-25 deg at 0.25 Hz
/// around its start, faded in and out.
[[nodiscard]] core::TrajectorySpec simulatedPatientMotion(const core::SessionRequest& request);

/// The request's simulation, set up as a session's is (patient, load, target, start, the
/// profile's period, the sensor seed) but behind no bus and no loop: for rigs that wire the rest
/// themselves (the CAN tests and benchmarks). request.device is not looked at. Throws as open().
[[nodiscard]] std::unique_ptr<device::SimulatedPlant> makeSimulation(
    const core::SessionRequest& request);

}  // namespace hybridarm::app
