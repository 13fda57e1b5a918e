#pragma once
/// `--plant can`: the CanPlant on a kernel SocketCAN interface (the profile's `can.interface`), on
/// the wall clock, owning its channel. open() validates the profile, opens the interface with
/// receive filters for the profile's COB-IDs and error frames enabled, and runs the start-up.
/// Thread: one owner; read()/write() real-time safe (CanPlant's). open() throws core::ProfileError
/// (bad "can" section) or CanStartupError (interface cannot be opened — the transport's message,
/// e.g. no SocketCAN in this kernel — or start-up failed).

#include <memory>
#include <string>
#include <vector>

#include "device/can/canopen/can_plant.h"
#include "device/can/transport/socketcan_channel.h"

namespace hybridarm::device::can {

class SocketCanPlant final : public core::Plant {
 public:
  [[nodiscard]] static std::unique_ptr<SocketCanPlant> open(const core::DeviceProfile& profile,
                                                            double period_s);

  [[nodiscard]] std::string_view name() const noexcept override { return plant_->name(); }
  [[nodiscard]] std::size_t jointCount() const noexcept override { return 1; }
  [[nodiscard]] double periodSeconds() const noexcept override { return plant_->periodSeconds(); }
  core::ExchangeStatus read(core::SensorFrame& out) noexcept override { return plant_->read(out); }
  core::ExchangeStatus write(const core::CommandFrame& in) noexcept override {
    return plant_->write(in);
  }

  [[nodiscard]] CanPlant& master() noexcept { return *plant_; }
  [[nodiscard]] const std::vector<std::string>& startupReport() const noexcept { return report_; }

 private:
  explicit SocketCanPlant(SocketCanChannel channel) : channel_(std::move(channel)) {}

  SocketCanChannel channel_;
  SteadyBusClock clock_;
  std::unique_ptr<CanPlant> plant_;
  std::vector<std::string> report_;
};

/// The kernel receive filters for a bus: every COB-ID the master receives (heartbeats, EMCY, SDO
/// responses, TPDOs of both nodes).
[[nodiscard]] std::vector<CanFilter> masterReceiveFilters(const CanBusConfig& config);

}  // namespace hybridarm::device::can
