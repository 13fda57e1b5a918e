#include "core/profile/device_profile.h"

#include <cmath>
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
    if (it == node_.end()) fail(child(key), std::string("is missing (expected ") + std::string(expected) + ")");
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
    if (i < lo || i > hi) fail(child(key), "value " + v.dump() + " is out of range, allowed " + range);
    return static_cast<int>(i);
  }

  std::string string(std::string_view key, bool allow_empty) {
    const json& v = require(key, "a string");
    if (!v.is_string()) fail(child(key), "must be a string, got " + typeName(v) + " " + v.dump());
    auto s = v.get<std::string>();
    if (!allow_empty && s.empty()) fail(child(key), "must not be empty");
    return s;
  }

  std::string optionalString(std::string_view key) { return has(key) ? string(key, true) : std::string(); }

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
      fail(path, "must be a number in " + describe(range, unit) + ", got " + typeName(v) + " " + v.dump());
    }
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(path, "must be a finite number, got " + formatNumber(d));
    if (!range.contains(d)) {
      fail(path, "value " + formatNumber(d) + " is out of range, allowed " + describe(range, unit));
    }
    return d;
  }

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw ProfileError(path, std::string(source_) + ": " + (path.empty() ? "profile" : path) + " " + what);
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
    r.fail(r.child("com_m"), "must be an array of two numbers [rho1, rho2] in m, got " + com.dump());
  }
  for (int i = 0; i < 2; ++i) {
    l.com_m[i] = r.checkedNumber(com[static_cast<std::size_t>(i)],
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
  d.motor_peak_torque_nm =
      r.number("motor_peak_torque_nm", {d.motor_nominal_torque_nm, 50.0}, "N m (at least the nominal torque)");
  d.gearhead_max_output_torque_nm = r.number("gearhead_max_output_torque_nm", {0.0, 500.0, true}, "N m");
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
  if (g.range_max_rad <= g.range_min_rad) r.fail(r.child("range_max_deg"), "must be greater than range_min_deg");
  constexpr double kEps = 1e-9;
  if (g.range_min_rad < g.bundle_q_min_rad - kEps || g.range_max_rad > g.bundle_q_max_rad + kEps) {
    r.fail(r.child("range_min_deg"),
           "the joint range [" + formatNumber(radToDeg(g.range_min_rad)) + ", " +
               formatNumber(radToDeg(g.range_max_rad)) +
               "] deg must lie inside the bundles' mounted range [bundle_q_min_deg, bundle_q_max_deg]");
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
      r.fail(r.child(key) + ".max_contraction_m",
             "value " + formatNumber(b.max_contraction_m) + " m is smaller than the contraction the mounted range needs, r (q_max - q_min) = " +
                 formatNumber(span_m) + " m");
    }
  }
  r.rejectUnknown();
  return j;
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

DeviceProfile defaultProfile() { return parseProfile(defaultProfileText(), "<built-in paper-j2.json>"); }

}  // namespace hybridarm::core
