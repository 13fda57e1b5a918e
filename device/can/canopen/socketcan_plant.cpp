#include "device/can/canopen/socketcan_plant.h"

#include "device/can/canopen/canopen_codec.h"

namespace hybridarm::device::can {

std::vector<CanFilter> masterReceiveFilters(const CanBusConfig& config) {
  std::vector<CanFilter> f;
  for (const auto* n : {&config.drive, &config.pneumatic}) {
    for (const std::uint32_t base : {kHeartbeatBase, kEmcyBase, kSdoTxBase})
      f.push_back({base + n->node_id, 0x7FF, false});
    for (const auto& l : n->tpdos) f.push_back({l.cob_id, 0x7FF, false});
  }
  return f;
}

std::unique_ptr<SocketCanPlant> SocketCanPlant::open(const core::DeviceProfile& profile,
                                                     double period_s) {
  const CanBusConfig config = makeCanBusConfig(profile, period_s);  // before anything is sent
  SocketCanOptions options;
  options.filters = masterReceiveFilters(config);
  options.error_frames = true;
  SocketCanOpenResult opened = SocketCanChannel::open(config.interface_name, options);
  if (!opened) throw CanStartupError(opened.error);
  std::unique_ptr<SocketCanPlant> p(new SocketCanPlant(std::move(*opened.channel)));
  p->plant_ = std::make_unique<CanPlant>(profile, period_s, p->channel_, p->clock_, nullptr);
  p->report_ = p->plant_->start();
  return p;
}

}  // namespace hybridarm::device::can
