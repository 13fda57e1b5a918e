// The emulated pneumatic node's deadline (#16, docs/can-protocol.md): the firmware requirement's
// steps, one by one, on hand-picked times.
#include "device/can/emulation/pneumatic_deadline.h"

#include <gtest/gtest.h>

namespace hybridarm::device::can {
namespace {

constexpr std::int64_t kMs = 1'000'000;
const PneumaticDeadline::Openings kCommand{3000, 0, 0, 2500};

TEST(PneumaticDeadline, WaitsForTheFirstRpdoThenClosesEveryValveThenVents) {
  PneumaticDeadline d;
  d.check(100 * kMs, 3, 2000);  // no RPDO since the NMT start: not armed
  EXPECT_EQ(d.state(), PneumaticWatchdog::kCommanded);
  d.onRpdo(200 * kMs);
  d.check(203 * kMs, 3, 2000);  // 3 ms silent: not longer than the deadline
  EXPECT_EQ(d.state(), PneumaticWatchdog::kCommanded);
  EXPECT_EQ(d.apply(kCommand, 200), kCommand);
  d.check(204 * kMs, 3, 2000);
  EXPECT_EQ(d.state(), PneumaticWatchdog::kHolding);
  EXPECT_EQ(d.closedNs(), 204 * kMs);
  EXPECT_EQ(d.apply(kCommand, 200), (PneumaticDeadline::Openings{0, 0, 0, 0}));
  d.check(2203 * kMs, 3, 2000);  // 3 + 2000 ms: still holding
  EXPECT_EQ(d.state(), PneumaticWatchdog::kHolding);
  d.check(2204 * kMs, 3, 2000);
  EXPECT_EQ(d.state(), PneumaticWatchdog::kVenting);
  EXPECT_EQ(d.ventNs(), 2204 * kMs);
  EXPECT_EQ(d.apply(kCommand, 200), (PneumaticDeadline::Openings{0, 200, 0, 200}));
}

TEST(PneumaticDeadline, ARpdoResumesTheCommandAndAnNmtCommandDisarms) {
  PneumaticDeadline d;
  d.onRpdo(0);
  d.check(10 * kMs, 3, 2000);
  ASSERT_EQ(d.state(), PneumaticWatchdog::kHolding);
  d.onRpdo(11 * kMs);
  EXPECT_EQ(d.state(), PneumaticWatchdog::kCommanded);
  EXPECT_EQ(d.apply(kCommand, 200), kCommand);
  d.restart();
  d.check(100 * kMs, 3, 2000);  // disarmed until the next RPDO
  EXPECT_EQ(d.state(), PneumaticWatchdog::kCommanded);
}

TEST(PneumaticDeadline, ADeadlineOfZeroIsOff) {
  PneumaticDeadline d;
  d.onRpdo(0);
  d.check(10'000 * kMs, 0, 2000);
  EXPECT_EQ(d.state(), PneumaticWatchdog::kCommanded);
}

}  // namespace
}  // namespace hybridarm::device::can
