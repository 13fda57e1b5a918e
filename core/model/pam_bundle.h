#pragma once
/// A bundle of braided pneumatic artificial muscles (PAMs) fed through one valve: the paper's
/// quadratic-spring force model, the common form of its equations (1) and (2).
/// Units: force N, contraction m, gauge pressure kPa. Pure functions, real-time safe, no throw.

namespace hybridarm::core {

/// Parameters of one PAM bundle (paper section 2: D, Ln, Cmax and the empirical k coefficients).
struct PamBundleParams {
  int muscle_count = 0;            ///< muscles in parallel in the bundle (a: 2, b: 4)
  double k0_n_per_m2 = 0.0;        ///< k_ao / k_bo: passive coefficient [N/m^2]
  double k1_n_per_m2_kpa = 0.0;    ///< k_a1 / k_b1: pressure coefficient [N/(m^2 kPa)]
  double diameter_m = 0.0;         ///< D, muscle diameter [m]
  double rest_length_m = 0.0;      ///< Ln, initial (rest) length [m]
  double max_contraction_m = 0.0;  ///< Cmax, maximum contraction [m]
  double max_pressure_kpa = 0.0;   ///< highest gauge pressure the muscles are rated for [kPa]
};

/// Where the model stands for a given contraction and pressure.
enum class BundleValidity {
  kValid,                 ///< 0 <= contraction <= Cmax, pressure >= 0
  kStretchedBeyondRest,   ///< contraction < 0: angle outside the mounted range; clamped to 0
  kBeyondMaxContraction,  ///< contraction > Cmax: the muscle would push; force clamped to 0
  kNegativePressure,      ///< gauge pressure < 0 (vacuum): clamped to 0 kPa
};

struct BundleForce {
  double force_n = 0.0;  ///< pulling force, never negative: a muscle cannot push [N]
  BundleValidity validity = BundleValidity::kValid;
};

/// (1)/(2): F = (k0 + k1 p)(Ln - x)(Cmax - x), x = the bundle's contraction.
/// Outside the model's validity the inputs are clamped as BundleValidity documents.
BundleForce bundleForce(const PamBundleParams& bundle, double pressure_kpa, double contraction_m);

}  // namespace hybridarm::core
