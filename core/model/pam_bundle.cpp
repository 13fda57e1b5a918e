#include "core/model/pam_bundle.h"

#include <algorithm>

namespace hybridarm::core {

BundleForce bundleForce(const PamBundleParams& bundle, double pressure_kpa, double contraction_m) {
  BundleForce out;
  // A contraction past Cmax makes (Cmax - x) negative: the printed polynomial would push. A braided
  // muscle only pulls, so the force is zero there. Past full extension (x < 0) the cable would have
  // to stretch the muscle beyond its mounted length; the mechanism's end stops prevent it, so the
  // model is held at its boundary value x = 0.
  double x = contraction_m;
  if (x < 0.0) {
    x = 0.0;
    out.validity = BundleValidity::kStretchedBeyondRest;
  } else if (x > bundle.max_contraction_m) {
    out.validity = BundleValidity::kBeyondMaxContraction;
    return out;
  }
  double p = pressure_kpa;
  if (p < 0.0) {
    p = 0.0;
    if (out.validity == BundleValidity::kValid) out.validity = BundleValidity::kNegativePressure;
  }
  const double stiffness = bundle.k0_n_per_m2 + bundle.k1_n_per_m2_kpa * p;  // N/m^2
  out.force_n =
      std::max(0.0, stiffness * (bundle.rest_length_m - x) * (bundle.max_contraction_m - x));
  return out;
}

}  // namespace hybridarm::core
