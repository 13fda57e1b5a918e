#pragma once
/// Identification of the joint's load from a recorded motion (#20): by linear least squares on
/// the torque balance (9), (14), (15) with the paper's models,
///   Qp(pa, pb, q) (1)-(3) + n Qm / C - (Jm + Jtr) n^2 q'' / C        [the torques we know]
///     = Jl q'' + g (-M rho1 sin q + M rho2 cos q) + N q' + Tc sign(q')   (13), (10), (11)
/// with the relaxed arm's own viscosity inside N. The unknowns theta = [Jl, M rho1, M rho2, N, Tc]
/// enter linearly. q' and q'' come from the recorded angle by Savitzky-Golay differentiation
/// (quadratic, centred: the motion is recorded, so the filter need not be causal). Each parameter
/// comes with a 95 % confidence interval from the residual's variance, on rows thinned to one per
/// `row_stride` samples so that the residuals are closer to independent. A fit that explains too
/// little, or a motion that does not excite every parameter, is refused with the reason.
/// Units SI: rad, rad/s, N m, kg m^2, kg m; pressures kPa gauge. Eigen; no Qt, no I/O. Not
/// real-time.

#include <numbers>
#include <optional>
#include <span>
#include <string>

#include "core/profile/device_profile.h"

namespace hybridarm::core {

/// The recorded motion, one entry per control period.
struct IdentificationInput {
  std::span<const double> t_s;
  std::span<const double> q_rad;
  std::span<const double> pa_kpa;
  std::span<const double> pb_kpa;
  std::span<const double> motor_torque_nm;  ///< the drive's actual value, at the motor axis
  /// 1 where the device drove the joint (drive enabled, supervisor running); rows elsewhere are
  /// not used. Empty: every sample.
  std::span<const double> driving;
};

struct IdentificationOptions {
  int derivative_half_window = 20;   ///< Savitzky-Golay window 2 h + 1 samples (41 ms at 1 kHz)
  int row_stride = 10;               ///< one regression row per this many samples
  double min_velocity_rad_s = 0.05;  ///< slower rows are left out: sign(q') is not known there
  double wall_margin_rad = 0.02;     ///< rows this close to the joint's range ends are left out
  double min_range_rad = 20.0 * std::numbers::pi / 180.0;  ///< 20 deg of motion at least
  /// RMS residual / RMS of the known torques: a relaxed arm's fit leaves about 1 %, a patient
  /// who moves on their own 26 % (docs/control.md "Identifying the arm").
  double max_relative_residual = 0.15;
  double max_gravity_ci_fraction = 0.05;  ///< the 95 % CI of M g l within 5 % of it
  std::size_t min_rows = 200;
};

/// One identified parameter: its estimate and the half-width of its 95 % confidence interval.
struct Estimate {
  double value = 0.0;
  double ci95 = 0.0;
};

struct IdentifiedLoad {
  Estimate inertia_kgm2;       ///< Jl (13), exoskeleton with the arm
  Estimate mass_com_x_kgm;     ///< M rho1 (10)
  Estimate mass_com_y_kgm;     ///< M rho2 (10)
  Estimate viscous_nms;        ///< N (11), the relaxed arm's viscosity included
  Estimate coulomb_nm;         ///< Tc (11)
  Estimate gravity_moment_nm;  ///< M g |rho|: the gravity torque's amplitude
  double com_angle_rad = 0.0;  ///< atan2(rho2, rho1)
  double residual_rms_nm = 0.0;
  double relative_residual = 0.0;  ///< residual RMS / RMS of the known torques
  double range_rad = 0.0;          ///< of the rows used
  std::size_t rows = 0;
  /// Empty: the fit is accepted. Otherwise why it is refused, in a clinician's words.
  std::string refusal;
  [[nodiscard]] bool accepted() const noexcept { return refusal.empty(); }
};

/// Identifies the load of `joint` from `in` (all spans of one length, at least 2 h + 1 long).
/// Throws std::invalid_argument for spans of different lengths or too short a record.
[[nodiscard]] IdentifiedLoad identifyLoad(const JointProfile& joint, double gravity_m_s2,
                                          const IdentificationInput& in,
                                          const IdentificationOptions& options = {});

}  // namespace hybridarm::core
