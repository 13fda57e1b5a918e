// One control cycle's CANopen frames (#7, target <= 1 us): encode the drive's RPDO1, the pneumatic
// node's RPDO1 and SYNC from SI commands, decode the drive's TPDO1 and TPDO2 and the pneumatic
// node's TPDO1 into SI readings — the codec and scaling work of CanPlant::write() + read()
// without the socket. And one whole exchange over the socketpair with the emulated nodes and the
// simulated physics (syscalls and RK4 included), for scale.
#include <benchmark/benchmark.h>

#include "core/profile/device_profile.h"
#include "device/can/canopen/can_bus_config.h"
#include "device/can/canopen/can_scaling.h"
#include "device/can/canopen/canopen_codec.h"
#include "device/can/canopen/cia402.h"
#include "device/can/emulation/emulated_can_plant.h"

namespace hc = hybridarm::device::can;

static void BM_EncodeDecodeOneCycle(benchmark::State& state) {
  const hc::CanBusConfig c = hc::makeCanBusConfig(hybridarm::core::defaultProfile(), 1e-3);
  hc::RawSignals tx{};
  hc::RawSignals rx{};
  // The TPDOs a node would send, prepared once.
  hc::RawSignals node{};
  node[static_cast<std::size_t>(hc::Signal::kStatusword)] = 0x0237;
  node[static_cast<std::size_t>(hc::Signal::kTorqueActual)] = 300;
  node[static_cast<std::size_t>(hc::Signal::kVelocityActual)] = -123456;
  node[static_cast<std::size_t>(hc::Signal::kPressureA)] = 4000;
  node[static_cast<std::size_t>(hc::Signal::kJointAngle)] = 85561;
  const hc::CanFrame t1 = hc::encodePdo(c.drive.tpdos[0], node);
  const hc::CanFrame t2 = hc::encodePdo(c.drive.tpdos[1], node);
  const hc::CanFrame t3 = hc::encodePdo(c.pneumatic.tpdos[0], node);
  hc::Cia402Master master;
  double torque = 0.1;
  for (auto _ : state) {
    const auto st = hc::stateFromStatusword(
        static_cast<std::uint16_t>(rx[static_cast<std::size_t>(hc::Signal::kStatusword)]));
    tx[static_cast<std::size_t>(hc::Signal::kControlword)] = master.controlword(true, st);
    tx[static_cast<std::size_t>(hc::Signal::kTargetTorque)] =
        hc::torqueToPerMille(torque, c.rated_torque_nm);
    tx[static_cast<std::size_t>(hc::Signal::kInletA)] = hc::openingToRaw(0.3);
    tx[static_cast<std::size_t>(hc::Signal::kExhaustA)] = hc::openingToRaw(0.0);
    tx[static_cast<std::size_t>(hc::Signal::kInletB)] = hc::openingToRaw(0.0);
    tx[static_cast<std::size_t>(hc::Signal::kExhaustB)] = hc::openingToRaw(0.7);
    hc::CanFrame r1 = hc::encodePdo(c.drive.rpdos[0], tx);
    hc::CanFrame r2 = hc::encodePdo(c.pneumatic.rpdos[0], tx);
    hc::CanFrame sync = hc::encodeSync(c.sync_cob_id, 0);
    benchmark::DoNotOptimize(r1);
    benchmark::DoNotOptimize(r2);
    benchmark::DoNotOptimize(sync);
    bool ok = hc::decodePdo(c.drive.tpdos[0], t1, rx);
    ok &= hc::decodePdo(c.drive.tpdos[1], t2, rx);
    ok &= hc::decodePdo(c.pneumatic.tpdos[0], t3, rx);
    double q = hc::countsToAngle(rx[static_cast<std::size_t>(hc::Signal::kJointAngle)]);
    double pa = hc::rawToPressure(rx[static_cast<std::size_t>(hc::Signal::kPressureA)]);
    double tq = hc::perMilleToTorque(rx[static_cast<std::size_t>(hc::Signal::kTorqueActual)],
                                     c.rated_torque_nm);
    double v = hc::rawToVelocity(rx[static_cast<std::size_t>(hc::Signal::kVelocityActual)]);
    benchmark::DoNotOptimize(ok);
    benchmark::DoNotOptimize(q);
    benchmark::DoNotOptimize(pa);
    benchmark::DoNotOptimize(tq);
    benchmark::DoNotOptimize(v);
    torque = -torque;
  }
}
BENCHMARK(BM_EncodeDecodeOneCycle);

static void BM_ExchangeOverSocketpairWithEmulatedNodes(benchmark::State& state) {
  auto plant = hc::makeEmulatedCanPlant(hybridarm::core::defaultProfile());
  hybridarm::core::CommandFrame cmd;
  cmd.joint_count = 1;
  hybridarm::core::SensorFrame f;
  for (auto _ : state) {
    benchmark::DoNotOptimize(plant->write(cmd));
    benchmark::DoNotOptimize(plant->read(f));
  }
  state.counters["missed"] = static_cast<double>(plant->master().counters().reads_missed);
}
BENCHMARK(BM_ExchangeOverSocketpairWithEmulatedNodes);

BENCHMARK_MAIN();
