#include "device/sim/valve_flow.h"

#include <gtest/gtest.h>

#include <cmath>

namespace hybridarm::device {
namespace {

// C = 0.39 dm^3/(s bar) = 3.9e-9 m^3/(s Pa), b = 0.3, T = T0 = 293.15 K:
// choked coefficient C rho0 = 3.9e-9 * 1.185 = 4.6215e-9 kg/(s Pa).
const Iso6358Orifice kValve(ValveParams{0.39, 0.3}, 0.999, 293.15);

TEST(Iso6358, ChokedFlowIsProportionalToUpstreamPressureOnly) {
  // p1 = 701.325 kPa: 4.6215e-9 * 701325 = 3.241173e-3 kg/s, for any p2 / p1 <= b.
  EXPECT_NEAR(kValve.massFlowKgS(701325.0, 101325.0), 3.2411735e-3, 1e-9);
  EXPECT_NEAR(kValve.massFlowKgS(701325.0, 0.3 * 701325.0), 3.2411735e-3, 1e-9);
  EXPECT_DOUBLE_EQ(kValve.massFlowKgS(701325.0, 1000.0), kValve.chokedFlowKgS(701325.0));
}

TEST(Iso6358, SubsonicFlowFollowsTheEllipticLaw) {
  // p2 / p1 = 0.6: psi = sqrt(1 - ((0.6 - 0.3) / 0.7)^2) = 0.9035079; p1 = 500 kPa:
  // 4.6215e-9 * 5e5 * 0.9035079 = 2.0877809e-3 kg/s.
  EXPECT_NEAR(kValve.massFlowKgS(5.0e5, 3.0e5), 2.0877809e-3, 1e-9);
}

TEST(Iso6358, LaminarRegionJoinsContinuouslyAndVanishesAtEqualPressures) {
  const double p1 = 2.0e5;
  const double at = kValve.massFlowKgS(p1, 0.999 * p1);
  // A 1e-12 relative step of p2 across the joint moves the flow by r / (1 - r) * 1e-12 = 1e-9 of
  // itself on either side (the local slope), not by a jump.
  EXPECT_NEAR(kValve.massFlowKgS(p1, 0.999 * p1 * (1.0 - 1e-12)), at, 1.1e-9 * at);
  EXPECT_NEAR(kValve.massFlowKgS(p1, 0.999 * p1 * (1.0 + 1e-12)), at, 1.1e-9 * at);
  // Linear from there to zero: half the pressure drop, half the flow.
  EXPECT_NEAR(kValve.massFlowKgS(p1, 0.9995 * p1), 0.5 * at, 1e-12);
  EXPECT_EQ(kValve.massFlowKgS(p1, p1), 0.0);
  // Its slope is finite: psi(0.999) / 0.001 = 0.0534332 / 0.001 per unit pressure ratio.
  EXPECT_NEAR(kValve.laminarConductanceKgSPa(), 4.6215e-9 * 53.43315, 1e-12);
}

TEST(Iso6358, FlowReversesWithThePressureDifference) {
  EXPECT_DOUBLE_EQ(kValve.massFlowKgS(3.0e5, 5.0e5), -kValve.massFlowKgS(5.0e5, 3.0e5));
}

TEST(Iso6358, ClosedOrificeHasNoFlow) {
  const Iso6358Orifice closed(ValveParams{0.0, 0.3}, 0.999, 293.15);
  EXPECT_FALSE(closed.open());
  EXPECT_EQ(closed.massFlowKgS(7.0e5, 1.0e5), 0.0);
}

TEST(Iso6358, WarmerAirFlowsLessMass) {
  // sqrt(T0 / T): at 323.15 K the choked mass flow is sqrt(293.15 / 323.15) = 0.9524515 of it.
  const Iso6358Orifice warm(ValveParams{0.39, 0.3}, 0.999, 323.15);
  EXPECT_NEAR(warm.massFlowKgS(7.0e5, 1.0e5) / kValve.massFlowKgS(7.0e5, 1.0e5), 0.9524515, 1e-7);
}

}  // namespace
}  // namespace hybridarm::device
