#include "core/profile/device_profile.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/model/units.h"
#include "core/profile/value_range.h"

namespace hybridarm::core {
namespace {

using nlohmann::json;

using Range = ValueRange;

std::string describe(const Range& r, std::string_view unit) {
  std::string s = r.describe();
  if (!unit.empty()) s += std::string(" ") + std::string(unit);
  return s;
}

/// Walks one JSON object, remembers its path for messages and which keys were read, so that an
/// unknown (misspelt) key is an error rather than a silently ignored setting.
class ObjectReader {
 public:
  ObjectReader(const json& node, std::string path, std::string_view source)
      : node_(node), path_(std::move(path)), source_(source) {
    if (!node_.is_object()) fail(path_, "must be an object, got " + typeName(node_));
  }

  [[nodiscard]] std::string child(std::string_view key) const {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  }

  const json& require(std::string_view key, std::string_view expected) {
    seen_.insert(std::string(key));
    const auto it = node_.find(std::string(key));
    if (it == node_.end())
      fail(child(key), std::string("is missing (expected ") + std::string(expected) + ")");
    return *it;
  }

  [[nodiscard]] bool has(std::string_view key) const { return node_.contains(std::string(key)); }

  double number(std::string_view key, const Range& range, std::string_view unit) {
    const std::string expected = "a number in " + describe(range, unit);
    const json& v = require(key, expected);
    return checkedNumber(v, child(key), range, unit);
  }

  int integer(std::string_view key, int lo, int hi) {
    const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    const json& v = require(key, "an integer in " + range);
    if (!v.is_number_integer()) {
      fail(child(key), "must be an integer in " + range + ", got " + typeName(v) + " " + v.dump());
    }
    const auto i = v.get<long long>();
    if (i < lo || i > hi)
      fail(child(key), "value " + v.dump() + " is out of range, allowed " + range);
    return static_cast<int>(i);
  }

  std::string string(std::string_view key, bool allow_empty) {
    const json& v = require(key, "a string");
    if (!v.is_string()) fail(child(key), "must be a string, got " + typeName(v) + " " + v.dump());
    auto s = v.get<std::string>();
    if (!allow_empty && s.empty()) fail(child(key), "must not be empty");
    return s;
  }

  std::string optionalString(std::string_view key) {
    return has(key) ? string(key, true) : std::string();
  }

  /// Call after reading every known key.
  void rejectUnknown() const {
    for (const auto& [key, value] : node_.items()) {
      if (!seen_.contains(key)) {
        std::string known;
        for (const auto& k : seen_) known += (known.empty() ? "" : ", ") + k;
        fail(child(key), "is not a known field here (known: " + known + ")");
      }
    }
  }

  double checkedNumber(const json& v, const std::string& path, const Range& range,
                       std::string_view unit) const {
    if (!v.is_number()) {
      fail(path, "must be a number in " + describe(range, unit) + ", got " + typeName(v) + " " +
                     v.dump());
    }
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(path, "must be a finite number, got " + formatNumber(d));
    if (!range.contains(d)) {
      fail(path, "value " + formatNumber(d) + " is out of range, allowed " + describe(range, unit));
    }
    return d;
  }

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw ProfileError(
        path, std::string(source_) + ": " + (path.empty() ? "profile" : path) + " " + what);
  }

  static std::string typeName(const json& v) {
    if (v.is_null()) return "null";
    if (v.is_boolean()) return "a boolean";
    if (v.is_number()) return "a number";
    if (v.is_string()) return "a string";
    if (v.is_array()) return "an array";
    return "an object";
  }

 private:
  const json& node_;
  std::string path_;
  std::string_view source_;
  std::set<std::string> seen_;
};

constexpr Range kPositive{0.0, 1e9, true, false};

PamBundleParams readBundle(ObjectReader& parent, std::string_view key, std::string_view source) {
  ObjectReader r(parent.require(key, "an object"), parent.child(key), source);
  PamBundleParams b;
  b.muscle_count = r.integer("muscle_count", 1, 16);
  b.k0_n_per_m2 = r.number("k0_n_per_m2", {0.0, 1e5}, "N/m^2");
  b.k1_n_per_m2_kpa = r.number("k1_n_per_m2_kpa", {0.0, 1e4}, "N/(m^2 kPa)");
  b.diameter_m = r.number("diameter_m", {0.0, 0.1, true}, "m");
  b.rest_length_m = r.number("rest_length_m", {0.0, 2.0, true}, "m");
  b.max_contraction_m = r.number("max_contraction_m", {0.0, b.rest_length_m, true, true}, "m");
  b.max_pressure_kpa = r.number("max_pressure_kpa", {0.0, 1000.0, true}, "kPa");
  r.rejectUnknown();
  return b;
}

LoadParams readLoad(ObjectReader& parent, std::string_view key, std::string_view source) {
  ObjectReader r(parent.require(key, "an object"), parent.child(key), source);
  LoadParams l;
  l.mass_kg = r.number("mass_kg", {0.0, 50.0, true}, "kg");
  const json& com = r.require("com_m", "an array of two numbers [rho1, rho2] in m");
  if (!com.is_array() || com.size() != 2) {
    r.fail(r.child("com_m"),
           "must be an array of two numbers [rho1, rho2] in m, got " + com.dump());
  }
  for (int i = 0; i < 2; ++i) {
    l.com_m[i] =
        r.checkedNumber(com[static_cast<std::size_t>(i)],
                        r.child("com_m") + "[" + std::to_string(i) + "]", {-1.0, 1.0}, "m");
  }
  l.inertia_kgm2 = r.number("inertia_kgm2", {0.0, 10.0, true}, "kg m^2");
  r.rejectUnknown();
  return l;
}

DriveTrainParams readDriveTrain(ObjectReader& parent, std::string_view source) {
  ObjectReader r(parent.require("drive_train", "an object"), parent.child("drive_train"), source);
  DriveTrainParams d;
  d.rotor_inertia_kgm2 = r.number("rotor_inertia_kgm2", {0.0, 1e-2}, "kg m^2");
  d.gearhead_inertia_kgm2 = r.number("gearhead_inertia_kgm2", {0.0, 1e-2}, "kg m^2");
  d.gearhead_ratio = r.number("gearhead_ratio", {1.0, 500.0}, "");
  d.belt_ratio = r.number("belt_ratio", {0.1, 50.0}, "");
  d.gearhead_efficiency = r.number("gearhead_efficiency", {0.0, 1.0, true}, "");
  d.motor_efficiency = r.number("motor_efficiency", {0.0, 1.0, true}, "");
  d.coulomb_friction_nm = r.number("coulomb_friction_nm", {0.0, 10.0}, "N m");
  d.viscous_friction_nms = r.number("viscous_friction_nms_per_rad", {0.0, 10.0}, "N m s/rad");
  d.motor_nominal_torque_nm = r.number("motor_nominal_torque_nm", {0.0, 10.0, true}, "N m");
  d.motor_peak_torque_nm = r.number("motor_peak_torque_nm", {d.motor_nominal_torque_nm, 50.0},
                                    "N m (at least the nominal torque)");
  d.gearhead_max_output_torque_nm =
      r.number("gearhead_max_output_torque_nm", {0.0, 500.0, true}, "N m");
  d.nominal_power_w = r.number("nominal_power_w", kPositive, "W");
  d.nominal_voltage_v = r.number("nominal_voltage_v", {0.0, 1000.0, true}, "V");
  r.rejectUnknown();
  return d;
}

JointGeometry readGeometry(ObjectReader& parent, std::string_view source) {
  ObjectReader r(parent.require("geometry", "an object"), parent.child("geometry"), source);
  JointGeometry g;
  constexpr Range kAngle{-360.0, 360.0};
  g.pulley_radius_m = r.number("pulley_radius_m", {0.0, 0.5, true}, "m");
  g.bundle_q_min_rad = degToRad(r.number("bundle_q_min_deg", kAngle, "deg"));
  g.bundle_q_max_rad = degToRad(r.number("bundle_q_max_deg", kAngle, "deg"));
  g.range_min_rad = degToRad(r.number("range_min_deg", kAngle, "deg"));
  g.range_max_rad = degToRad(r.number("range_max_deg", kAngle, "deg"));
  if (g.bundle_q_max_rad <= g.bundle_q_min_rad) {
    r.fail(r.child("bundle_q_max_deg"), "must be greater than bundle_q_min_deg");
  }
  if (g.range_max_rad <= g.range_min_rad)
    r.fail(r.child("range_max_deg"), "must be greater than range_min_deg");
  constexpr double kEps = 1e-9;
  if (g.range_min_rad < g.bundle_q_min_rad - kEps || g.range_max_rad > g.bundle_q_max_rad + kEps) {
    r.fail(r.child("range_min_deg"), "the joint range [" + formatNumber(radToDeg(g.range_min_rad)) +
                                         ", " + formatNumber(radToDeg(g.range_max_rad)) +
                                         "] deg must lie inside the bundles' mounted range "
                                         "[bundle_q_min_deg, bundle_q_max_deg]");
  }
  r.rejectUnknown();
  return g;
}

JointProfile readJoint(const json& node, const std::string& path, std::string_view source) {
  ObjectReader r(node, path, source);
  JointProfile j;
  j.params.name = r.string("name", false);
  j.params.geometry = readGeometry(r, source);
  j.params.pneumatics.bundle_a = readBundle(r, "bundle_a", source);
  j.params.pneumatics.bundle_b = readBundle(r, "bundle_b", source);
  j.params.drive_train = readDriveTrain(r, source);
  {
    ObjectReader loads(r.require("loads", "an object"), r.child("loads"), source);
    j.loads.exoskeleton = readLoad(loads, "exoskeleton", source);
    j.loads.exoskeleton_with_arm = readLoad(loads, "exoskeleton_with_arm", source);
    loads.rejectUnknown();
  }
  // Over the whole joint range each bundle must stay within its contraction: otherwise a muscle
  // would be asked to contract past Cmax inside the range the joint can reach.
  const auto& g = j.params.geometry;
  const double span_m = g.pulley_radius_m * (g.bundle_q_max_rad - g.bundle_q_min_rad);
  for (const auto* key : {"bundle_a", "bundle_b"}) {
    const auto& b = std::string_view(key) == "bundle_a" ? j.params.pneumatics.bundle_a
                                                        : j.params.pneumatics.bundle_b;
    if (span_m > b.max_contraction_m) {
      r.fail(
          r.child(key) + ".max_contraction_m",
          "value " + formatNumber(b.max_contraction_m) +
              " m is smaller than the contraction the mounted range needs, r (q_max - q_min) = " +
              formatNumber(span_m) + " m");
    }
  }
  r.rejectUnknown();
  return j;
}

/// "6040:00:16": index (hex), sub-index (hex), length in bits (decimal), CiA 301 7.4.7.
PdoEntry parsePdoEntry(ObjectReader& r, const json& v, const std::string& path) {
  const std::string expected =
      "a string \"IIII:SS:BITS\" (index and sub-index hex, bits 8, 16 or 32)";
  if (!v.is_string()) r.fail(path, "must be " + expected + ", got " + v.dump());
  const auto text = v.get<std::string>();
  unsigned index = 0;
  unsigned sub = 0;
  unsigned bits = 0;
  char tail = 0;
  if (text.size() > 16 ||
      std::sscanf(text.c_str(), "%4x:%2x:%2u%c", &index, &sub, &bits, &tail) != 3) {
    r.fail(path, "value \"" + text + "\" is not " + expected);
  }
  if (bits != 8 && bits != 16 && bits != 32) {
    r.fail(path,
           "value \"" + text + "\" has " + std::to_string(bits) + " bits, allowed 8, 16 or 32");
  }
  if (index == 0) r.fail(path, "value \"" + text + "\" maps index 0, which is no object");
  return {static_cast<std::uint16_t>(index), static_cast<std::uint8_t>(sub),
          static_cast<std::uint8_t>(bits)};
}

std::vector<PdoProfile> readPdos(ObjectReader& parent, std::string_view key,
                                 std::string_view source) {
  const json& arr = parent.require(key, "an array of 1 to 4 PDOs");
  const std::string path = parent.child(key);
  if (!arr.is_array() || arr.empty() || arr.size() > 4) {
    parent.fail(path, "must be an array of 1 to 4 PDOs, got " + ObjectReader::typeName(arr) +
                          (arr.is_array() ? " of " + std::to_string(arr.size()) : ""));
  }
  std::vector<PdoProfile> out;
  for (std::size_t i = 0; i < arr.size(); ++i) {
    const std::string ipath = path + "[" + std::to_string(i) + "]";
    ObjectReader r(arr[i], ipath, source);
    PdoProfile pdo;
    // 11-bit identifiers 0x181..0x57F: the PDO range of CiA 301's predefined connection set.
    pdo.cob_id = static_cast<std::uint32_t>(r.integer("cob_id", 0x181, 0x57F));
    const json& objs = r.require("objects", "an array of 1 to 8 mapped objects");
    if (!objs.is_array() || objs.empty() || objs.size() > 8) {
      r.fail(r.child("objects"), "must be an array of 1 to 8 mapped objects, got " + objs.dump());
    }
    unsigned total = 0;
    for (std::size_t k = 0; k < objs.size(); ++k) {
      const PdoEntry e =
          parsePdoEntry(r, objs[k], r.child("objects") + "[" + std::to_string(k) + "]");
      total += e.bits;
      pdo.entries.push_back(e);
    }
    if (total > 64) {
      r.fail(r.child("objects"),
             "maps " + std::to_string(total) + " bits, more than the 64 of a CAN frame");
    }
    r.rejectUnknown();
    out.push_back(std::move(pdo));
  }
  return out;
}

CanNodeProfile readCanNode(ObjectReader& parent, std::string_view key, std::string_view source) {
  ObjectReader r(parent.require(key, "an object"), parent.child(key), source);
  CanNodeProfile n;
  n.node_id = r.integer("node_id", 1, 127);
  n.heartbeat_period_ms = r.integer("heartbeat_period_ms", 1, 10000);
  n.heartbeat_timeout_ms = r.integer("heartbeat_timeout_ms", 1, 60000);
  if (n.heartbeat_timeout_ms <= n.heartbeat_period_ms) {
    r.fail(r.child("heartbeat_timeout_ms"), "value " + std::to_string(n.heartbeat_timeout_ms) +
                                                " ms must exceed heartbeat_period_ms (" +
                                                std::to_string(n.heartbeat_period_ms) + " ms)");
  }
  n.boot_timeout_ms = r.integer("boot_timeout_ms", 1, 60000);
  n.sdo_timeout_ms = r.integer("sdo_timeout_ms", 1, 10000);
  n.rpdos = readPdos(r, "rpdos", source);
  n.tpdos = readPdos(r, "tpdos", source);
  r.rejectUnknown();
  return n;
}

ProfileSafety readSafety(ObjectReader& parent, std::string_view source) {
  ObjectReader r(parent.require("safety", "an object"), "safety", source);
  ProfileSafety s;
  const auto number = [&r](std::string_view key, double& into, const Range& range,
                           std::string_view unit, double scale) {
    if (r.has(key)) into = scale * r.number(key, range, unit);
  };
  const auto count = [&r](std::string_view key, std::uint32_t& into) {
    if (r.has(key)) into = static_cast<std::uint32_t>(r.integer(key, 1, 10000));
  };
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  number("velocity_limit_max_deg_s", s.velocity_limit_max_rad_s, {30.0, 720.0}, "deg/s", kDeg);
  number("interaction_yield_nm", s.interaction_yield_nm, {0.5, 20.0}, "N m", 1.0);
  number("interaction_stop_nm", s.interaction_stop_nm, {0.5, 30.0}, "N m", 1.0);
  number("interaction_persist_ms", s.interaction_persist_s, {10.0, 5000.0}, "ms", 1e-3);
  number("watchdog_window_ms", s.watchdog_window_s, {10.0, 10000.0}, "ms", 1e-3);
  count("watchdog_bad_exchanges_per_window", s.watchdog_bad_exchanges_per_window);
  count("watchdog_overruns_per_window", s.watchdog_overruns_per_window);
  number("position_disagreement_deg", s.position_disagreement_rad, {0.2, 20.0}, "deg", kDeg);
  number("operator_lease_ms", s.operator_lease_s, {100.0, 5000.0}, "ms", 1e-3);
  number("stiffness_max_nm_per_rad", s.controller.stiffness_max_nm_per_rad, {1.0, 1000.0},
         "N m/rad", 1.0);
  number("damping_max_nms_per_rad", s.controller.damping_max_nms_per_rad, {0.1, 100.0}, "N m s/rad",
         1.0);
  number("frequency_max_rad_s", s.controller.frequency_max_rad_s, {0.1, 12.0}, "rad/s", 1.0);
  if (s.interaction_stop_nm <= s.interaction_yield_nm) {
    r.fail("safety.interaction_stop_nm",
           "must exceed interaction_yield_nm: the safe stop comes after the yield");
  }
  r.rejectUnknown();
  return s;
}

CanProfile readCan(ObjectReader& parent, std::string_view source) {
  ObjectReader r(parent.require("can", "an object"), "can", source);
  CanProfile c;
  c.interface_name = r.string("interface", false);
  if (c.interface_name.size() > 15) {  // IFNAMSIZ - 1
    r.fail("can.interface", "\"" + c.interface_name +
                                "\" is longer than the 15 characters of a Linux interface name");
  }
  c.bitrate_bit_s = r.integer("bitrate_bit_s", 10000, 1000000);
  const std::set<int> rates{10000, 20000, 50000, 125000, 250000, 500000, 800000, 1000000};
  if (!rates.contains(c.bitrate_bit_s)) {
    r.fail("can.bitrate_bit_s",
           "value " + std::to_string(c.bitrate_bit_s) +
               " is not a CiA 301 bit rate (10k, 20k, 50k, 125k, 250k, 500k, 800k, 1M)");
  }
  c.sync_cob_id = static_cast<std::uint32_t>(r.integer("sync_cob_id", 1, 0x7FF));
  c.response_wait_us = r.integer("response_wait_us", 50, 100000);
  c.drive_rpdo_timeout_ms = r.integer("drive_rpdo_timeout_ms", 1, 1000);
  c.drive = readCanNode(r, "drive", source);
  c.pneumatic = readCanNode(r, "pneumatic_node", source);
  if (c.drive.node_id == c.pneumatic.node_id) {
    r.fail("can.pneumatic_node.node_id",
           "value " + std::to_string(c.pneumatic.node_id) + " is the drive's node ID too");
  }
  // Every identifier on the bus once: SYNC, NMT, each node's EMCY, SDO pair, heartbeat, PDOs.
  std::vector<std::pair<std::uint32_t, std::string>> ids{{0x000, "NMT"},
                                                         {c.sync_cob_id, "can.sync_cob_id"}};
  for (const auto* node : {"drive", "pneumatic_node"}) {
    const CanNodeProfile& n = std::string_view(node) == "drive" ? c.drive : c.pneumatic;
    const auto id = static_cast<std::uint32_t>(n.node_id);
    const std::string base = std::string("can.") + node;
    ids.emplace_back(0x080 + id, base + " EMCY");
    ids.emplace_back(0x580 + id, base + " SDO response");
    ids.emplace_back(0x600 + id, base + " SDO request");
    ids.emplace_back(0x700 + id, base + " heartbeat");
    for (std::size_t i = 0; i < n.rpdos.size(); ++i)
      ids.emplace_back(n.rpdos[i].cob_id, base + ".rpdos[" + std::to_string(i) + "].cob_id");
    for (std::size_t i = 0; i < n.tpdos.size(); ++i)
      ids.emplace_back(n.tpdos[i].cob_id, base + ".tpdos[" + std::to_string(i) + "].cob_id");
  }
  for (std::size_t i = 0; i < ids.size(); ++i) {
    for (std::size_t k = 0; k < i; ++k) {
      if (ids[i].first == ids[k].first) {
        char hex[16];
        std::snprintf(hex, sizeof hex, "0x%03X", static_cast<unsigned>(ids[i].first));
        const std::string field =
            ids[i].second.find(' ') == std::string::npos ? ids[i].second : ids[k].second;
        throw ProfileError(field, std::string(source) + ": " + field + " COB-ID " + hex +
                                      " is used twice (" + ids[k].second + " and " + ids[i].second +
                                      ")");
      }
    }
  }
  r.rejectUnknown();
  return c;
}

}  // namespace

const JointProfile* DeviceProfile::findJoint(std::string_view joint_name) const {
  for (const auto& j : joints) {
    if (j.params.name == joint_name) return &j;
  }
  return nullptr;
}

DeviceProfile parseProfile(std::string_view json_text, std::string_view source) {
  json root;
  try {
    root = json::parse(json_text.begin(), json_text.end());
  } catch (const json::parse_error& e) {
    // nlohmann's message carries line and column; NaN and Infinity literals end up here too,
    // since JSON has no such numbers.
    throw ProfileError("", std::string(source) + ": not valid JSON: " + e.what());
  } catch (const json::exception& e) {
    // A number too large for a double (1e999) is valid JSON that no double can hold.
    throw ProfileError("", std::string(source) + ": a number is not finite: " + e.what());
  }
  ObjectReader r(root, "", source);
  const std::string format = r.string("format", false);
  if (format != "hybridarm-device-profile") {
    r.fail("format", "must be \"hybridarm-device-profile\", got \"" + format + "\"");
  }
  r.integer("format_version", 1, 1);
  DeviceProfile p;
  p.name = r.string("name", false);
  p.description = r.optionalString("description");
  p.gravity_m_s2 = r.number("gravity_m_s2", {0.0, 20.0}, "m/s^2");
  if (r.has("control_period_ms")) {
    p.control_period_s = 1e-3 * r.number("control_period_ms", {0.5, 10.0}, "ms");
  }
  const json& joints = r.require("joints", "an array of 1 to 4 joints");
  if (!joints.is_array() || joints.empty() || joints.size() > 4) {
    r.fail("joints", "must be an array of 1 to 4 joints, got " + ObjectReader::typeName(joints) +
                         (joints.is_array() ? " of " + std::to_string(joints.size()) : ""));
  }
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const std::string path = "joints[" + std::to_string(i) + "]";
    JointProfile j = readJoint(joints[i], path, source);
    if (p.findJoint(j.params.name) != nullptr) {
      r.fail(path + ".name", "\"" + j.params.name + "\" names another joint already");
    }
    p.joints.push_back(std::move(j));
  }
  if (r.has("safety")) p.safety = readSafety(r, source);
  for (JointProfile& j : p.joints) j.ratings = p.safety.controller;
  if (r.has("can")) p.can = readCan(r, source);
  r.rejectUnknown();
  return p;
}

DeviceProfile loadProfileFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ProfileError("", path.string() + ": cannot open the profile file for reading");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ProfileError("", path.string() + ": error while reading the profile file");
  return parseProfile(text.str(), path.string());
}

DeviceProfile defaultProfile() {
  return parseProfile(defaultProfileText(), "<built-in paper-j2.json>");
}

}  // namespace hybridarm::core
