#include "core/profile/device_profile.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/model/units.h"

namespace hybridarm::core {
namespace {

using nlohmann::json;

json defaultJson() { return json::parse(defaultProfileText()); }

/// Parses `j` and returns the ProfileError it must raise.
ProfileError errorOf(const std::string& text) {
  try {
    parseProfile(text, "test.json");
  } catch (const ProfileError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for: " << text.substr(0, 200);
  return ProfileError("", "");
}
ProfileError errorOf(const json& j) { return errorOf(j.dump()); }

TEST(DeviceProfile, DefaultHoldsThePapersValues) {
  const DeviceProfile p = defaultProfile();
  ASSERT_EQ(p.joints.size(), 1u);
  const JointProfile& j2 = p.joints.front();
  EXPECT_EQ(j2.params.name, "J2");
  EXPECT_DOUBLE_EQ(j2.params.geometry.pulley_radius_m, 0.0315);
  EXPECT_DOUBLE_EQ(j2.params.geometry.bundle_q_min_rad, degToRad(180.0));
  EXPECT_DOUBLE_EQ(j2.params.geometry.bundle_q_max_rad, degToRad(290.0));
  EXPECT_EQ(j2.params.pneumatics.bundle_a.muscle_count, 2);
  EXPECT_EQ(j2.params.pneumatics.bundle_b.muscle_count, 4);
  EXPECT_DOUBLE_EQ(j2.params.pneumatics.bundle_a.k0_n_per_m2, 603.0);
  EXPECT_DOUBLE_EQ(j2.params.pneumatics.bundle_a.k1_n_per_m2_kpa, 8.61);
  EXPECT_DOUBLE_EQ(j2.params.pneumatics.bundle_b.k0_n_per_m2, 1245.0);
  EXPECT_DOUBLE_EQ(j2.params.pneumatics.bundle_b.k1_n_per_m2_kpa, 17.43);
  EXPECT_DOUBLE_EQ(j2.params.pneumatics.bundle_a.rest_length_m, 0.390);
  EXPECT_DOUBLE_EQ(j2.params.pneumatics.bundle_a.max_contraction_m, 0.156);
  EXPECT_DOUBLE_EQ(j2.params.drive_train.rotor_inertia_kgm2, 170e-7);
  EXPECT_DOUBLE_EQ(j2.params.drive_train.gearhead_inertia_kgm2, 5.1e-7);
  EXPECT_DOUBLE_EQ(j2.params.drive_train.gearRatio(), 20.0);
  EXPECT_DOUBLE_EQ(j2.params.drive_train.gearhead_efficiency, 0.89);
  EXPECT_DOUBLE_EQ(j2.params.drive_train.coulomb_friction_nm, 0.360);
  EXPECT_DOUBLE_EQ(j2.params.drive_train.viscous_friction_nms, 0.250);
  EXPECT_DOUBLE_EQ(j2.params.drive_train.motor_nominal_torque_nm, 0.434);
  EXPECT_DOUBLE_EQ(j2.params.drive_train.gearhead_max_output_torque_nm, 7.0);
  EXPECT_DOUBLE_EQ(j2.loads.exoskeleton.mass_kg, 0.882);
  EXPECT_DOUBLE_EQ(j2.loads.exoskeleton.com_m.x(), 0.219);
  EXPECT_DOUBLE_EQ(j2.loads.exoskeleton.com_m.y(), 0.039);
  EXPECT_DOUBLE_EQ(j2.loads.exoskeleton.inertia_kgm2, 0.061);
  EXPECT_DOUBLE_EQ(j2.loads.exoskeleton_with_arm.mass_kg, 4.354);
  EXPECT_DOUBLE_EQ(j2.loads.exoskeleton_with_arm.com_m.x(), 0.283);
  EXPECT_DOUBLE_EQ(j2.loads.exoskeleton_with_arm.com_m.y(), 0.008);
  EXPECT_DOUBLE_EQ(j2.loads.exoskeleton_with_arm.inertia_kgm2, 0.594);
}

TEST(DeviceProfile, ShippedFileEqualsTheBuiltInDefault) {
  const auto file = loadProfileFile(std::filesystem::path(HYBRIDARM_SOURCE_DIR) /
                                    "resources/profiles/paper-j2.json");
  EXPECT_EQ(file.name, defaultProfile().name);
  EXPECT_DOUBLE_EQ(file.joints.front().loads.exoskeleton.mass_kg, 0.882);
}

TEST(DeviceProfile, SeveralJointsAreSupported) {
  json j = defaultJson();
  json j3 = j["joints"][0];
  j3["name"] = "J3";
  j["joints"].push_back(j3);
  const auto p = parseProfile(j.dump(), "test.json");
  ASSERT_EQ(p.joints.size(), 2u);
  EXPECT_NE(p.findJoint("J3"), nullptr);
  EXPECT_EQ(p.findJoint("J9"), nullptr);
}

TEST(DeviceProfileError, MissingFieldIsNamed) {
  json j = defaultJson();
  j["joints"][0]["bundle_a"].erase("k0_n_per_m2");
  const auto e = errorOf(j);
  EXPECT_EQ(e.field(), "joints[0].bundle_a.k0_n_per_m2");
  EXPECT_NE(std::string(e.what()).find("is missing"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("test.json"), std::string::npos) << e.what();
}

TEST(DeviceProfileError, WrongTypeIsNamedWithItsValue) {
  json j = defaultJson();
  j["joints"][0]["drive_train"]["gearhead_ratio"] = "ten";
  const auto e = errorOf(j);
  EXPECT_EQ(e.field(), "joints[0].drive_train.gearhead_ratio");
  EXPECT_NE(std::string(e.what()).find("must be a number"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("\"ten\""), std::string::npos) << e.what();
}

TEST(DeviceProfileError, NaNLiteralIsRejected) {
  // JSON has no NaN; a file that writes one is not valid JSON, and the message says where.
  std::string text = defaultJson().dump(2);
  const auto pos = text.find("0.882");
  text.replace(pos, 5, "NaN");
  const auto e = errorOf(text);
  EXPECT_NE(std::string(e.what()).find("not valid JSON"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("line"), std::string::npos) << e.what();
}

TEST(DeviceProfileError, InfiniteNumberIsRejected) {
  std::string text = defaultJson().dump(2);
  const auto pos = text.find("0.882");
  text.replace(pos, 5, "1e999");
  const auto e = errorOf(text);
  EXPECT_NE(std::string(e.what()).find("not finite"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("1e999"), std::string::npos) << e.what();
}

TEST(DeviceProfileError, NegativeMassNamesTheAllowedRange) {
  json j = defaultJson();
  j["joints"][0]["loads"]["exoskeleton_with_arm"]["mass_kg"] = -4.354;
  const auto e = errorOf(j);
  EXPECT_EQ(e.field(), "joints[0].loads.exoskeleton_with_arm.mass_kg");
  const std::string what = e.what();
  EXPECT_NE(what.find("-4.354"), std::string::npos) << what;
  EXPECT_NE(what.find("(0, 50] kg"), std::string::npos) << what;
}

TEST(DeviceProfileError, OutOfRangeEfficiency) {
  json j = defaultJson();
  j["joints"][0]["drive_train"]["gearhead_efficiency"] = 1.2;
  const auto e = errorOf(j);
  EXPECT_EQ(e.field(), "joints[0].drive_train.gearhead_efficiency");
  EXPECT_NE(std::string(e.what()).find("(0, 1]"), std::string::npos) << e.what();
}

TEST(DeviceProfileError, OutOfRangeInteger) {
  json j = defaultJson();
  j["joints"][0]["bundle_b"]["muscle_count"] = 0;
  const auto e = errorOf(j);
  EXPECT_EQ(e.field(), "joints[0].bundle_b.muscle_count");
  EXPECT_NE(std::string(e.what()).find("[1, 16]"), std::string::npos) << e.what();
}

TEST(DeviceProfileError, PeakTorqueBelowNominal) {
  json j = defaultJson();
  j["joints"][0]["drive_train"]["motor_peak_torque_nm"] = 0.2;
  EXPECT_EQ(errorOf(j).field(), "joints[0].drive_train.motor_peak_torque_nm");
}

TEST(DeviceProfileError, UnknownFieldIsRejected) {
  json j = defaultJson();
  j["joints"][0]["geometry"]["pulley_radius"] = 0.03;  // misspelt: the unit suffix is missing
  const auto e = errorOf(j);
  EXPECT_EQ(e.field(), "joints[0].geometry.pulley_radius");
  EXPECT_NE(std::string(e.what()).find("not a known field"), std::string::npos) << e.what();
}

TEST(DeviceProfileError, MalformedJson) {
  const auto e = errorOf(std::string(R"({"format": "hybridarm-device-profile", )"));
  EXPECT_NE(std::string(e.what()).find("not valid JSON"), std::string::npos) << e.what();
}

TEST(DeviceProfileError, WrongFormatTag) {
  json j = defaultJson();
  j["format"] = "something-else";
  EXPECT_EQ(errorOf(j).field(), "format");
}

TEST(DeviceProfileError, UnsupportedFormatVersion) {
  json j = defaultJson();
  j["format_version"] = 2;
  EXPECT_EQ(errorOf(j).field(), "format_version");
}

TEST(DeviceProfileError, JointRangeOutsideTheMountedRange) {
  json j = defaultJson();
  j["joints"][0]["geometry"]["range_max_deg"] = 300.0;
  const auto e = errorOf(j);
  EXPECT_EQ(e.field(), "joints[0].geometry.range_min_deg");
  EXPECT_NE(std::string(e.what()).find("mounted range"), std::string::npos) << e.what();
}

TEST(DeviceProfileError, ContractionTooSmallForTheMountedRange) {
  // r (q_max - q_min) = 0.0315 * 110 deg = 0.0605 m > 0.05 m
  json j = defaultJson();
  j["joints"][0]["bundle_a"]["max_contraction_m"] = 0.05;
  EXPECT_EQ(errorOf(j).field(), "joints[0].bundle_a.max_contraction_m");
}

TEST(DeviceProfileError, ComMustBeTwoNumbers) {
  json j = defaultJson();
  j["joints"][0]["loads"]["exoskeleton"]["com_m"] = json::array({0.2});
  EXPECT_EQ(errorOf(j).field(), "joints[0].loads.exoskeleton.com_m");
}

TEST(DeviceProfileError, DuplicateJointName) {
  json j = defaultJson();
  j["joints"].push_back(j["joints"][0]);
  EXPECT_EQ(errorOf(j).field(), "joints[1].name");
}

TEST(DeviceProfileError, NoJoints) {
  json j = defaultJson();
  j["joints"] = json::array();
  EXPECT_EQ(errorOf(j).field(), "joints");
}

TEST(DeviceProfileError, UnreadableFile) {
  try {
    loadProfileFile("/nonexistent/dir/profile.json");
    FAIL() << "no error";
  } catch (const ProfileError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/profile.json"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

// The "can" section (#7): optional, read into DeviceProfile::can, every rule names its field.
TEST(CanProfile, TheDefaultProfileCarriesTheBus) {
  const DeviceProfile p = defaultProfile();
  ASSERT_TRUE(p.can.has_value());
  EXPECT_EQ(p.can->interface_name, "can0");
  EXPECT_EQ(p.can->bitrate_bit_s, 1000000);
  EXPECT_EQ(p.can->drive.node_id, 1);
  EXPECT_EQ(p.can->pneumatic.node_id, 2);
  ASSERT_EQ(p.can->drive.tpdos.size(), 2u);
  EXPECT_EQ(p.can->drive.tpdos[0].cob_id, 0x181u);
  ASSERT_EQ(p.can->drive.tpdos[0].entries.size(), 3u);
  EXPECT_EQ(p.can->drive.tpdos[0].entries[2].index, 0x606C);
  EXPECT_EQ(p.can->drive.tpdos[0].entries[2].bits, 32);
  EXPECT_EQ(p.can->drive.heartbeat_timeout_ms, 50);
}

TEST(CanProfile, TheSectionIsOptional) {
  json j = defaultJson();
  j.erase("can");
  EXPECT_FALSE(parseProfile(j.dump(), "test.json").can.has_value());
}

TEST(CanProfile, ABitRateThatIsNotACia301RateIsRefused) {
  json j = defaultJson();
  j["can"]["bitrate_bit_s"] = 300000;
  const auto e = errorOf(j);
  EXPECT_EQ(e.field(), "can.bitrate_bit_s");
  EXPECT_STREQ(
      e.what(),
      "test.json: can.bitrate_bit_s value 300000 is not a CiA 301 bit rate (10k, 20k, 50k, 125k, "
      "250k, 500k, 800k, 1M)");
}

TEST(CanProfile, NodeIdsMustDifferAndFitSevenBits) {
  json j = defaultJson();
  j["can"]["pneumatic_node"]["node_id"] = 1;
  EXPECT_EQ(errorOf(j).field(), "can.pneumatic_node.node_id");
  j = defaultJson();
  j["can"]["drive"]["node_id"] = 128;
  const auto e = errorOf(j);
  EXPECT_EQ(e.field(), "can.drive.node_id");
  EXPECT_STREQ(e.what(),
               "test.json: can.drive.node_id value 128 is out of range, allowed [1, 127]");
}

TEST(CanProfile, ACobIdUsedTwiceIsRefusedNamingBoth) {
  json j = defaultJson();
  j["can"]["pneumatic_node"]["tpdos"][0]["cob_id"] = 0x181;  // the drive's TPDO1
  const auto e = errorOf(j);
  EXPECT_EQ(e.field(), "can.pneumatic_node.tpdos[0].cob_id");
  EXPECT_STREQ(e.what(),
               "test.json: can.pneumatic_node.tpdos[0].cob_id COB-ID 0x181 is used twice "
               "(can.drive.tpdos[0].cob_id and can.pneumatic_node.tpdos[0].cob_id)");
  j = defaultJson();
  j["can"]["drive"]["rpdos"][0]["cob_id"] = 0x582;  // the pneumatic node's SDO response
  EXPECT_EQ(errorOf(j).field(), "can.drive.rpdos[0].cob_id");
}

TEST(CanProfile, MappedObjectsAreParsedAndCheckedForForm) {
  json j = defaultJson();
  j["can"]["drive"]["rpdos"][0]["objects"][1] = "6071:00:24";
  auto e = errorOf(j);
  EXPECT_EQ(e.field(), "can.drive.rpdos[0].objects[1]");
  EXPECT_STREQ(e.what(),
               "test.json: can.drive.rpdos[0].objects[1] value \"6071:00:24\" has 24 bits, allowed "
               "8, 16 or 32");
  j["can"]["drive"]["rpdos"][0]["objects"][1] = "target torque";
  EXPECT_EQ(errorOf(j).field(), "can.drive.rpdos[0].objects[1]");
  j = defaultJson();
  j["can"]["drive"]["tpdos"][0]["objects"].push_back("6064:00:32");  // 16 + 16 + 32 + 32 bits
  e = errorOf(j);
  EXPECT_EQ(e.field(), "can.drive.tpdos[0].objects");
  EXPECT_STREQ(
      e.what(),
      "test.json: can.drive.tpdos[0].objects maps 96 bits, more than the 64 of a CAN frame");
}

TEST(CanProfile, TimeoutsAreChecked) {
  json j = defaultJson();
  j["can"]["drive"]["heartbeat_timeout_ms"] =
      10;  // equal to the period: every jitter would trip it
  const auto e = errorOf(j);
  EXPECT_EQ(e.field(), "can.drive.heartbeat_timeout_ms");
  EXPECT_STREQ(e.what(),
               "test.json: can.drive.heartbeat_timeout_ms value 10 ms must exceed "
               "heartbeat_period_ms (10 ms)");
  j = defaultJson();
  j["can"]["drive"].erase("sdo_timeout_ms");
  EXPECT_EQ(errorOf(j).field(), "can.drive.sdo_timeout_ms");
  j = defaultJson();
  j["can"]["interfce"] = "can1";  // misspelt
  EXPECT_EQ(errorOf(j).field(), "can.interfce");
}

}  // namespace
}  // namespace hybridarm::core
