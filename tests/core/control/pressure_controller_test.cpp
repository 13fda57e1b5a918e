#include "core/control/pressure_controller.h"

#include <gtest/gtest.h>

#include <cmath>

namespace hybridarm::core {
namespace {

TEST(PressureController, OpensTheInletBelowAndTheExhaustAboveTheSetPoint) {
  PressureController c({40.0, 0.0, 1.0}, 1e-3);
  const auto fill = c.update(100.0, 80.0);
  EXPECT_DOUBLE_EQ(fill.inlet_opening, 0.5);  // 20 kPa / 40 kPa band
  EXPECT_DOUBLE_EQ(fill.exhaust_opening, 0.0);
  const auto vent = c.update(100.0, 180.0);
  EXPECT_DOUBLE_EQ(vent.inlet_opening, 0.0);
  EXPECT_DOUBLE_EQ(vent.exhaust_opening, 1.0);
  EXPECT_EQ(vent.mode, BundleCommandMode::kValves);
}

TEST(PressureController, BothValvesRestInTheDeadband) {
  PressureController c({40.0, 0.25, 1.0}, 1e-3);
  const auto hold = c.update(100.0, 100.5);
  EXPECT_DOUBLE_EQ(hold.inlet_opening, 0.0);
  EXPECT_DOUBLE_EQ(hold.exhaust_opening, 0.0);
}

TEST(PressureController, IntegralRemovesAPersistentErrorAndDoesNotWindUp) {
  PressureController c({40.0, 0.25, 0.0}, 1e-3);
  // A leak holds the pressure 4 kPa low: the integral keeps opening the inlet further.
  const double first = c.update(100.0, 96.0).inlet_opening;
  double later = 0.0;
  for (int i = 0; i < 1000; ++i) later = c.update(100.0, 96.0).inlet_opening;
  EXPECT_GT(later, first + 0.3);
  // Saturated for a long time, then the error reverses: the exhaust opens at once.
  for (int i = 0; i < 10000; ++i) c.update(500.0, 0.0);
  EXPECT_GT(c.update(100.0, 150.0).exhaust_opening, 0.0);
}

TEST(PressureController, NaNMeasurementClosesBothValves) {
  PressureController c({40.0, 0.25, 1.0}, 1e-3);
  const auto cmd = c.update(100.0, std::nan(""));
  EXPECT_DOUBLE_EQ(cmd.inlet_opening, 0.0);
  EXPECT_DOUBLE_EQ(cmd.exhaust_opening, 0.0);
}

}  // namespace
}  // namespace hybridarm::core
