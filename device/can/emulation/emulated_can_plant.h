#pragma once
/// `--plant can-emulated`: the complete CAN path without hardware. A CanPlant (the master) on one
/// end of a socketpair SocketCanChannel, the emulated drive and pneumatic node on the other end,
/// backed by a SimulatedPlant. On the simulation clock (default) the nodes are serviced in the
/// master's thread from within write(), after the frames went through the socket: deterministic,
/// one period of plant time per exchange. read() adds the simulation's truth (Qh, exact state) to
/// the frame that came over the bus, so run figures can be compared with `--plant sim`; the
/// sensor values themselves are the decoded PDOs.
/// Thread: one owner, as any Plant; read()/write() real-time safe. create() is set-up and throws
/// core::ProfileError (bad "can" section), CanStartupError (start-up failed), std::system_error
/// (no socketpair), std::invalid_argument (bad SimConfig).

#include <memory>
#include <string>
#include <vector>

#include "device/can/canopen/can_plant.h"
#include "device/can/emulation/emulated_exoskeleton.h"
#include "device/can/transport/socketcan_channel.h"
#include "device/sim/simulated_plant.h"

namespace hybridarm::device::can {

class EmulatedCanPlant final : public core::Plant {
 public:
  /// Takes a simulated plant already set up (load, patient, target, initial state). Does not
  /// start the bus: call start() (create() does), or inject start-up faults first.
  EmulatedCanPlant(const core::DeviceProfile& profile, std::unique_ptr<SimulatedPlant> sim);
  ~EmulatedCanPlant() override;

  /// CanPlant::start(): reset, SDO configuration, NMT start, first exchange. Returns the report.
  std::vector<std::string> start() { return master_->start(); }

  [[nodiscard]] std::string_view name() const noexcept override { return "can-emulated"; }
  [[nodiscard]] std::size_t jointCount() const noexcept override { return 1; }
  [[nodiscard]] double periodSeconds() const noexcept override { return master_->periodSeconds(); }
  core::ExchangeStatus read(core::SensorFrame& out) noexcept override;
  core::ExchangeStatus write(const core::CommandFrame& in) noexcept override {
    return master_->write(in);
  }

  [[nodiscard]] CanPlant& master() noexcept { return *master_; }
  [[nodiscard]] EmulatedExoskeleton& nodes() noexcept { return *nodes_; }
  [[nodiscard]] SimulatedPlant& sim() noexcept { return *sim_; }
  [[nodiscard]] ManualBusClock& clock() noexcept { return clock_; }
  [[nodiscard]] SocketCanChannel& masterChannel() noexcept { return pair_.a; }

 private:
  ManualBusClock clock_;
  SocketCanPair pair_;
  std::unique_ptr<SimulatedPlant> sim_;
  std::unique_ptr<EmulatedExoskeleton> nodes_;
  std::unique_ptr<CanPlant> master_;
};

/// Builds and starts the emulated CAN plant on `sim` (set up by the caller, e.g. makeRunSession's).
[[nodiscard]] std::unique_ptr<EmulatedCanPlant> makeEmulatedCanPlant(
    const core::DeviceProfile& profile, std::unique_ptr<SimulatedPlant> sim);
/// The same with a fresh SimulatedPlant(profile, config).
[[nodiscard]] std::unique_ptr<EmulatedCanPlant> makeEmulatedCanPlant(
    const core::DeviceProfile& profile, const SimConfig& config = {});

}  // namespace hybridarm::device::can
