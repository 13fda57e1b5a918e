#include "device/can/emulation/emulated_can_plant.h"

#include <stdexcept>

namespace hybridarm::device::can {

EmulatedCanPlant::EmulatedCanPlant(const core::DeviceProfile& profile,
                                   std::unique_ptr<SimulatedPlant> sim)
    : pair_(SocketCanChannel::socketPair("can-emulated", "can-emulated-nodes")),
      sim_(std::move(sim)) {
  if (!sim_) throw std::invalid_argument("EmulatedCanPlant: no simulated plant given");
  if (sim_->jointCount() != 1) {
    throw std::invalid_argument(
        "EmulatedCanPlant: the CAN bus carries one joint, the simulated plant has " +
        std::to_string(sim_->jointCount()));
  }
  const CanBusConfig config = makeCanBusConfig(profile, sim_->periodSeconds());
  nodes_ = std::make_unique<EmulatedExoskeleton>(config, *sim_, pair_.b, clock_);
  master_ =
      std::make_unique<CanPlant>(profile, sim_->periodSeconds(), pair_.a, clock_, nodes_.get());
}

EmulatedCanPlant::~EmulatedCanPlant() = default;

core::ExchangeStatus EmulatedCanPlant::read(core::SensorFrame& out) noexcept {
  const core::ExchangeStatus s = master_->read(out);
  const core::SensorFrame& truth = nodes_->lastFrame();
  out.truth_valid = truth.truth_valid;
  out.truth[0] = truth.truth[0];
  return s;
}

std::unique_ptr<EmulatedCanPlant> makeEmulatedCanPlant(const core::DeviceProfile& profile,
                                                       std::unique_ptr<SimulatedPlant> sim) {
  auto plant = std::make_unique<EmulatedCanPlant>(profile, std::move(sim));
  (void)plant->start();
  return plant;
}

std::unique_ptr<EmulatedCanPlant> makeEmulatedCanPlant(const core::DeviceProfile& profile,
                                                       const SimConfig& config) {
  return makeEmulatedCanPlant(profile, std::make_unique<SimulatedPlant>(profile, config));
}

}  // namespace hybridarm::device::can
