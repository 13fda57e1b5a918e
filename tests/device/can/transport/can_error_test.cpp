#include "device/can/transport/can_error.h"

#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>

namespace hybridarm::device::can {
namespace {

CanFrame errorFrame(std::uint32_t classes, std::array<std::uint8_t, 8> data = {}) {
  CanFrame f;
  f.flags = CanFrame::kError;
  f.id = classes;
  f.dlc = CAN_ERR_DLC;
  f.data = data;
  return f;
}

TEST(CanError, ADataFrameIsNotAnError) {
  CanFrame f;
  f.id = CAN_ERR_BUSOFF;
  EXPECT_FALSE(decodeCanError(f));
}

TEST(CanError, BusOffIsFatal) {
  auto e = decodeCanError(errorFrame(CAN_ERR_BUSOFF));
  ASSERT_TRUE(e);
  EXPECT_EQ(e->kind, CanBusErrorKind::kBusOff);
  EXPECT_TRUE(e->fatal());
  EXPECT_NE(describe(*e).find("bus-off"), std::string::npos);
}

TEST(CanError, ControllerSubcodesInDataByte1) {
  struct Case {
    std::uint8_t status;
    CanBusErrorKind kind;
    CanBusErrorSeverity severity;
    const char* text;
  };
  const Case cases[] = {
      {CAN_ERR_CRTL_RX_OVERFLOW, CanBusErrorKind::kRxOverflow, CanBusErrorSeverity::kWarning,
       "lost received frames"},
      {CAN_ERR_CRTL_TX_OVERFLOW, CanBusErrorKind::kTxOverflow, CanBusErrorSeverity::kWarning,
       "transmit overflow"},
      {CAN_ERR_CRTL_RX_WARNING, CanBusErrorKind::kErrorWarning, CanBusErrorSeverity::kWarning,
       "receive error counter reached 96"},
      {CAN_ERR_CRTL_TX_WARNING, CanBusErrorKind::kErrorWarning, CanBusErrorSeverity::kWarning,
       "transmit error counter reached 96"},
      {CAN_ERR_CRTL_RX_PASSIVE, CanBusErrorKind::kErrorPassive, CanBusErrorSeverity::kWarning,
       "receive error counter reached 128"},
      {CAN_ERR_CRTL_TX_PASSIVE, CanBusErrorKind::kErrorPassive, CanBusErrorSeverity::kWarning,
       "transmit error counter reached 128"},
      {CAN_ERR_CRTL_ACTIVE, CanBusErrorKind::kBackToErrorActive, CanBusErrorSeverity::kInfo,
       "recovered"},
      {CAN_ERR_CRTL_UNSPEC, CanBusErrorKind::kControllerProblem, CanBusErrorSeverity::kWarning,
       "controller problem"},
  };
  for (const Case& c : cases) {
    auto e = decodeCanError(errorFrame(CAN_ERR_CRTL, {0, c.status, 0, 0, 0, 0, 0, 0}));
    ASSERT_TRUE(e);
    EXPECT_EQ(e->kind, c.kind) << int(c.status);
    EXPECT_EQ(e->severity, c.severity) << int(c.status);
    EXPECT_EQ(e->controller_status, c.status);
    EXPECT_NE(describe(*e).find(c.text), std::string::npos) << describe(*e);
  }
}

TEST(CanError, TheMostSevereConditionLeadsAndAllAreKept) {
  // A controller reporting bus-off together with TX error passive and a restart.
  auto e = decodeCanError(errorFrame(CAN_ERR_BUSOFF | CAN_ERR_CRTL | CAN_ERR_RESTARTED,
                                     {0, CAN_ERR_CRTL_TX_PASSIVE, 0, 0, 0, 0, 0, 0}));
  ASSERT_TRUE(e);
  EXPECT_EQ(e->kind, CanBusErrorKind::kBusOff);
  EXPECT_TRUE(e->has(CanBusErrorKind::kErrorPassive));
  EXPECT_TRUE(e->has(CanBusErrorKind::kRestarted));
  EXPECT_FALSE(e->has(CanBusErrorKind::kNoAck));
  const std::string text = describe(*e);
  EXPECT_LT(text.find("bus-off"), text.find("error passive")) << text;
  EXPECT_NE(text.find("restarted"), std::string::npos) << text;
}

TEST(CanError, ProtocolViolationTypeAndLocation) {
  auto e = decodeCanError(errorFrame(CAN_ERR_PROT, {0, 0, CAN_ERR_PROT_STUFF | CAN_ERR_PROT_TX,
                                                    CAN_ERR_PROT_LOC_CRC_SEQ, 0, 0, 0, 0}));
  ASSERT_TRUE(e);
  EXPECT_EQ(e->kind, CanBusErrorKind::kProtocolViolation);
  EXPECT_EQ(e->severity, CanBusErrorSeverity::kWarning);
  EXPECT_EQ(describe(*e),
            "protocol violation: bit stuffing error, while transmitting at the CRC sequence");
}

TEST(CanError, AckTxTimeoutTransceiverLostArbitrationBusError) {
  auto ack = decodeCanError(errorFrame(CAN_ERR_ACK));
  ASSERT_TRUE(ack);
  EXPECT_EQ(ack->kind, CanBusErrorKind::kNoAck);
  EXPECT_NE(describe(*ack).find("no other node acknowledged"), std::string::npos);

  auto tx = decodeCanError(errorFrame(CAN_ERR_TX_TIMEOUT));
  ASSERT_TRUE(tx);
  EXPECT_EQ(tx->kind, CanBusErrorKind::kTxTimeout);

  auto trx = decodeCanError(errorFrame(CAN_ERR_TRX, {0, 0, 0, 0, CAN_ERR_TRX_CANL_SHORT_TO_GND}));
  ASSERT_TRUE(trx);
  EXPECT_EQ(trx->kind, CanBusErrorKind::kTransceiver);
  EXPECT_NE(describe(*trx).find("CAN_L shorted to ground"), std::string::npos);

  auto arb = decodeCanError(errorFrame(CAN_ERR_LOSTARB, {7}));
  ASSERT_TRUE(arb);
  EXPECT_EQ(arb->kind, CanBusErrorKind::kLostArbitration);
  EXPECT_EQ(arb->severity, CanBusErrorSeverity::kInfo);
  EXPECT_EQ(arb->lost_arbitration_bit, 7);
  EXPECT_NE(describe(*arb).find("at bit 7"), std::string::npos);

  auto bus = decodeCanError(errorFrame(CAN_ERR_BUSERROR));
  ASSERT_TRUE(bus);
  EXPECT_EQ(bus->kind, CanBusErrorKind::kBusError);

  auto restarted = decodeCanError(errorFrame(CAN_ERR_RESTARTED));
  ASSERT_TRUE(restarted);
  EXPECT_EQ(restarted->severity, CanBusErrorSeverity::kInfo);
}

TEST(CanError, ErrorCountersAndAnEmptyClass) {
  auto e = decodeCanError(
      errorFrame(CAN_ERR_CRTL | CAN_ERR_CNT, {0, CAN_ERR_CRTL_RX_WARNING, 0, 0, 0, 0, 100, 97}));
  ASSERT_TRUE(e);
  EXPECT_TRUE(e->has_error_counters);
  EXPECT_EQ(e->tx_error_count, 100);
  EXPECT_EQ(e->rx_error_count, 97);
  EXPECT_NE(describe(*e).find("transmit 100, receive 97"), std::string::npos) << describe(*e);

  auto none = decodeCanError(errorFrame(0));
  ASSERT_TRUE(none);
  EXPECT_EQ(none->kind, CanBusErrorKind::kUnspecified);
}

TEST(CanError, DetailBytesBeyondTheDlcReadAsZero) {
  CanFrame f = errorFrame(CAN_ERR_CRTL, {0, CAN_ERR_CRTL_RX_PASSIVE});
  f.dlc = 1;  // data[1] not reported
  auto e = decodeCanError(f);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->controller_status, 0);
  EXPECT_EQ(e->kind, CanBusErrorKind::kControllerProblem);
}

}  // namespace
}  // namespace hybridarm::device::can
