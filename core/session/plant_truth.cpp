#include "core/session/plant_truth.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

namespace hybridarm::core {
namespace {

/// `value` if set, checked to lie in [lo, hi] (lo excluded when `open_low`).
std::optional<double> checked(const std::optional<double>& value, const char* field, double lo,
                              double hi, bool open_low) {
  if (!value) return std::nullopt;
  const double v = *value;
  const bool low_ok = open_low ? v > lo : v >= lo;
  if (!std::isfinite(v) || !low_ok || v > hi) {
    std::ostringstream m;
    m << "the simulated plant's " << field << " = " << v << " must lie in "
      << (open_low ? "(" : "[") << lo << ", " << hi << "]";
    throw std::invalid_argument(m.str());
  }
  return v;
}

struct ResolvedTruth {
  LoadParams arm;
  double coulomb_nm = 0.0;
  double viscous_nms = 0.0;
};

ResolvedTruth resolve(const JointProfile& joint, const PlantTruth& t) {
  const LoadParams profile_arm = armOf(joint);
  const auto mass = checked(t.arm_mass_kg, "arm_mass_kg", 0.0, 50.0, true);
  const auto com = checked(t.arm_com_m, "arm_com_m", 0.0, 1.0, true);
  const auto inertia = checked(t.arm_inertia_kgm2, "arm_inertia_kgm2", 0.0, 10.0, true);
  const auto scale = checked(t.friction_scale, "friction_scale", 0.0, 10.0, false);
  const auto coulomb = checked(t.coulomb_friction_nm, "coulomb_friction_nm", 0.0, 50.0, false);
  const auto viscous = checked(t.viscous_friction_nms, "viscous_friction_nms", 0.0, 50.0, false);
  ResolvedTruth r;
  r.arm = profile_arm;
  const double l0 = profile_arm.com_m.norm();
  if (com && l0 <= 0.0) {
    throw std::invalid_argument(
        "plant truth: arm_com_m needs an arm whose centre of mass is off the axis in the profile");
  }
  if (mass) r.arm.mass_kg = *mass;
  if (com) r.arm.com_m = profile_arm.com_m * (*com / l0);
  const double l = r.arm.com_m.norm();
  // An inertia not given follows the point-mass law J ~ m l^2 from the profile's arm.
  r.arm.inertia_kgm2 = inertia ? *inertia
                               : profile_arm.inertia_kgm2 * (r.arm.mass_kg / profile_arm.mass_kg) *
                                     (l0 > 0.0 ? (l * l) / (l0 * l0) : 1.0);
  const auto& d = joint.params.drive_train;
  r.coulomb_nm = coulomb.value_or(d.coulomb_friction_nm * scale.value_or(1.0));
  r.viscous_nms = viscous.value_or(d.viscous_friction_nms * scale.value_or(1.0));
  return r;
}

}  // namespace

LoadParams armOf(const JointProfile& joint) {
  const LoadParams& e = joint.loads.exoskeleton;
  const LoadParams& wa = joint.loads.exoskeleton_with_arm;
  LoadParams arm;
  arm.mass_kg = wa.mass_kg - e.mass_kg;
  if (arm.mass_kg <= 0.0) {
    throw std::invalid_argument(
        "the profile's exoskeleton_with_arm load is not heavier than its "
        "exoskeleton: it has no arm to change");
  }
  arm.com_m = (wa.mass_kg * wa.com_m - e.mass_kg * e.com_m) / arm.mass_kg;
  arm.inertia_kgm2 = wa.inertia_kgm2 - e.inertia_kgm2;
  return arm;
}

LoadParams withArm(const LoadParams& exoskeleton, const LoadParams& arm) {
  LoadParams sum;
  sum.mass_kg = exoskeleton.mass_kg + arm.mass_kg;
  sum.com_m = (exoskeleton.mass_kg * exoskeleton.com_m + arm.mass_kg * arm.com_m) / sum.mass_kg;
  sum.inertia_kgm2 = exoskeleton.inertia_kgm2 + arm.inertia_kgm2;
  return sum;
}

DeviceProfile plantTruthProfile(const DeviceProfile& profile, const PlantTruth& truth) {
  DeviceProfile out = profile;
  if (!truth.any()) return out;
  JointProfile& joint = out.joints.front();  // the driven joint
  const ResolvedTruth r = resolve(joint, truth);
  joint.loads.exoskeleton_with_arm = withArm(joint.loads.exoskeleton, r.arm);
  joint.params.drive_train.coulomb_friction_nm = r.coulomb_nm;
  joint.params.drive_train.viscous_friction_nms = r.viscous_nms;
  return out;
}

nlohmann::json plantTruthJson(const DeviceProfile& profile, const PlantTruth& truth) {
  const ResolvedTruth r = resolve(profile.drivenJoint(), truth);
  nlohmann::json changed = nlohmann::json::array();
  const auto note = [&changed](const std::optional<double>& v, const char* name) {
    if (v) changed.push_back(name);
  };
  note(truth.arm_mass_kg, "arm_mass_kg");
  note(truth.arm_com_m, "arm_com_m");
  note(truth.arm_inertia_kgm2, "arm_inertia_kgm2");
  note(truth.friction_scale, "friction_scale");
  note(truth.coulomb_friction_nm, "coulomb_friction_nm");
  note(truth.viscous_friction_nms, "viscous_friction_nms");
  return {{"arm_mass_kg", r.arm.mass_kg},           {"arm_com_m", r.arm.com_m.norm()},
          {"arm_inertia_kgm2", r.arm.inertia_kgm2}, {"coulomb_friction_nm", r.coulomb_nm},
          {"viscous_friction_nms", r.viscous_nms},  {"differs_from_profile", changed}};
}

}  // namespace hybridarm::core
