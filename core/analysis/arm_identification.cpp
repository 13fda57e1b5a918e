#include "core/analysis/arm_identification.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "core/model/drive_train.h"
#include "core/model/pneumatic_drive.h"
#include "core/model/units.h"

namespace hybridarm::core {
namespace {

constexpr int kParameters = 5;  // Jl, M rho1, M rho2, N, Tc
using Row = Eigen::Matrix<double, 1, kParameters>;

/// Centred Savitzky-Golay derivatives of a quadratic fit over 2 h + 1 samples spaced dt.
struct Derivatives {
  double qd = 0.0;
  double qdd = 0.0;
};

class SavitzkyGolay {
 public:
  SavitzkyGolay(int h, double dt) : h_(h), dt_(dt) {
    double s2 = 0.0;
    for (int i = -h; i <= h; ++i) s2 += static_cast<double>(i * i);
    s2_ = s2;
    mean_i2_ = s2 / static_cast<double>(2 * h + 1);
    double s4 = 0.0;
    for (int i = -h; i <= h; ++i) {
      const double c = static_cast<double>(i * i) - mean_i2_;
      s4 += c * c;
    }
    s4_ = s4;
  }

  [[nodiscard]] Derivatives at(std::span<const double> q, std::size_t k) const {
    double first = 0.0;
    double second = 0.0;
    for (int i = -h_; i <= h_; ++i) {
      const double y = q[static_cast<std::size_t>(static_cast<long>(k) + i)];
      first += static_cast<double>(i) * y;
      second += (static_cast<double>(i * i) - mean_i2_) * y;
    }
    // y ~ a0 + a1 i + a2 i^2: q' = a1 / dt, q'' = 2 a2 / dt^2.
    return {first / s2_ / dt_, 2.0 * second / s4_ / (dt_ * dt_)};
  }

 private:
  int h_;
  double dt_;
  double s2_ = 0.0;
  double mean_i2_ = 0.0;
  double s4_ = 0.0;
};

struct Regression {
  std::vector<Row> rows;
  std::vector<double> known_nm;
  double q_min = 0.0;
  double q_max = 0.0;
  std::size_t forward = 0;
  std::size_t backward = 0;
};

void checkInput(const IdentificationInput& in, int h) {
  const std::size_t n = in.t_s.size();
  if (in.q_rad.size() != n || in.pa_kpa.size() != n || in.pb_kpa.size() != n ||
      in.motor_torque_nm.size() != n || (!in.driving.empty() && in.driving.size() != n)) {
    throw std::invalid_argument("identification: the recorded channels differ in length");
  }
  if (n < 2 * static_cast<std::size_t>(h) + 2)
    throw std::invalid_argument("identification: the record is shorter than the derivative window");
}

bool drivingAround(const IdentificationInput& in, std::size_t k, int h) {
  if (in.driving.empty()) return true;
  const auto hs = static_cast<std::size_t>(h);
  return in.driving[k - hs] != 0.0 && in.driving[k] != 0.0 && in.driving[k + hs] != 0.0;
}

/// The record's period and where it is not evenly spaced (samples the loop missed or the
/// recorder dropped): the derivative windows across such a gap would weigh the samples wrongly,
/// so their rows are left out. The period is the median step, which gaps do not move.
struct Spacing {
  double dt = 0.0;
  std::vector<std::size_t> gaps_before;  ///< [k]: uneven steps among the first k
  std::size_t gaps = 0;

  explicit Spacing(std::span<const double> t_s) : gaps_before(t_s.size(), 0) {
    std::vector<double> steps(t_s.size() - 1);
    for (std::size_t k = 1; k < t_s.size(); ++k) steps[k - 1] = t_s[k] - t_s[k - 1];
    std::vector<double> sorted = steps;
    std::nth_element(sorted.begin(),
                     sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
    dt = sorted[sorted.size() / 2];
    for (std::size_t k = 1; k < t_s.size(); ++k) {
      if (!(std::abs(steps[k - 1] - dt) <= 0.25 * dt)) ++gaps;
      gaps_before[k] = gaps;
    }
  }
  /// The window [k - h, k + h] holds no uneven step.
  [[nodiscard]] bool even(std::size_t k, std::size_t h) const {
    return gaps_before[k + h] == gaps_before[k - h];
  }
};

/// The rows of the regression: where the device drove, the joint moved, no end was near and the
/// derivative window is evenly spaced.
Regression buildRows(const JointProfile& joint, double g, const IdentificationInput& in,
                     const IdentificationOptions& o) {
  const int h = o.derivative_half_window;
  const std::size_t n = in.t_s.size();
  const Spacing spacing(in.t_s);
  const double dt = spacing.dt;
  const SavitzkyGolay sg(h, dt);
  const auto& geo = joint.params.geometry;
  const auto& d = joint.params.drive_train;
  const double gear = d.gearRatio();
  const double jr_n2 = (d.rotor_inertia_kgm2 + d.gearhead_inertia_kgm2) * gear * gear;
  const BundleMounting mount{geo.bundle_q_min_rad, geo.bundle_q_max_rad};
  Regression r;
  r.q_min = geo.range_max_rad;
  r.q_max = geo.range_min_rad;
  const auto hs = static_cast<std::size_t>(h);
  const auto stride = static_cast<std::size_t>(std::max(1, o.row_stride));
  for (std::size_t k = hs; k + hs < n; k += stride) {
    const double q = in.q_rad[k];
    if (!spacing.even(k, hs) || !drivingAround(in, k, h) ||
        q < geo.range_min_rad + o.wall_margin_rad || q > geo.range_max_rad - o.wall_margin_rad)
      continue;
    const Derivatives dq = sg.at(in.q_rad, k);
    if (std::abs(dq.qd) < o.min_velocity_rad_s) continue;
    const PneumaticTorque qp = pneumaticTorque(joint.params.pneumatics, geo.pulley_radius_m, mount,
                                               in.pa_kpa[k], in.pb_kpa[k], q);
    if (!qp.valid()) continue;
    const double qm = in.motor_torque_nm[k];
    // (16) and (12): the motor's torque and its inertia at the joint, through C by power flow.
    const double c =
        efficiencyFunction(powerFlowDirection(gear * qm, dq.qd), d.gearhead_efficiency);
    r.known_nm.push_back(qp.torque_nm + gear * qm / c - jr_n2 * dq.qdd / c);
    Row row;
    row << dq.qdd, -g * std::sin(q), g * std::cos(q), dq.qd, dq.qd > 0.0 ? 1.0 : -1.0;
    r.rows.push_back(row);
    r.q_min = std::min(r.q_min, q);
    r.q_max = std::max(r.q_max, q);
    ++(dq.qd > 0.0 ? r.forward : r.backward);
  }
  return r;
}

std::string format(const char* pattern, double a, double b = 0.0) {
  char text[256];
  std::snprintf(text, sizeof text, pattern, a, b);
  return text;
}

/// Why the rows cannot identify the load, before any fit; empty when they can.
std::string refusalBeforeFit(const Regression& r, const IdentificationOptions& o) {
  if (r.rows.size() < o.min_rows) {
    return format(
        "too few samples of motion: %.0f usable rows, at least %.0f are needed "
        "(a slow, steady motion of some seconds with the drive enabled)",
        static_cast<double>(r.rows.size()), static_cast<double>(o.min_rows));
  }
  if (r.q_max - r.q_min < o.min_range_rad) {
    return format("too small a range of motion: %.1f deg, at least %.1f deg are needed",
                  radToDeg(r.q_max - r.q_min), radToDeg(o.min_range_rad));
  }
  const double least = static_cast<double>(std::min(r.forward, r.backward));
  if (least < 0.1 * static_cast<double>(r.rows.size())) {
    return "the joint moved in one direction only: friction cannot be told from the arm's weight";
  }
  return {};
}

}  // namespace

IdentifiedLoad identifyLoad(const JointProfile& joint, double gravity_m_s2,
                            const IdentificationInput& in, const IdentificationOptions& options) {
  checkInput(in, options.derivative_half_window);
  IdentifiedLoad out;
  const Regression reg = buildRows(joint, gravity_m_s2, in, options);
  out.rows = reg.rows.size();
  out.range_rad = reg.rows.empty() ? 0.0 : reg.q_max - reg.q_min;
  out.refusal = refusalBeforeFit(reg, options);
  if (!out.accepted()) return out;
  const auto m = static_cast<Eigen::Index>(reg.rows.size());
  Eigen::MatrixXd a(m, kParameters);
  Eigen::VectorXd y(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    a.row(i) = reg.rows[static_cast<std::size_t>(i)];
    y(i) = reg.known_nm[static_cast<std::size_t>(i)];
  }
  const Eigen::VectorXd theta = a.colPivHouseholderQr().solve(y);
  const Eigen::VectorXd residual = y - a * theta;
  const double dof = static_cast<double>(m - kParameters);
  const double sigma2 = residual.squaredNorm() / dof;
  const Eigen::MatrixXd cov = sigma2 * (a.transpose() * a).inverse();
  const auto estimate = [&](int i) { return Estimate{theta(i), 1.96 * std::sqrt(cov(i, i))}; };
  out.inertia_kgm2 = estimate(0);
  out.mass_com_x_kgm = estimate(1);
  out.mass_com_y_kgm = estimate(2);
  out.viscous_nms = estimate(3);
  out.coulomb_nm = estimate(4);
  const double mx = theta(1);
  const double my = theta(2);
  const double moment = std::hypot(mx, my);
  // The CI of |M rho| by the delta method: the gradient is (mx, my) / |M rho|.
  const Eigen::Vector2d grad =
      moment > 0.0 ? Eigen::Vector2d(mx / moment, my / moment) : Eigen::Vector2d::Zero();
  const double var_moment = grad.transpose() * cov.block<2, 2>(1, 1) * grad;
  out.gravity_moment_nm = {gravity_m_s2 * moment, 1.96 * gravity_m_s2 * std::sqrt(var_moment)};
  out.com_angle_rad = std::atan2(my, mx);
  out.residual_rms_nm = std::sqrt(residual.squaredNorm() / static_cast<double>(m));
  out.relative_residual = out.residual_rms_nm / std::sqrt(y.squaredNorm() / static_cast<double>(m));
  if (!(out.relative_residual <= options.max_relative_residual)) {  // NaN too: no torque at all
    out.refusal = format(
        "the fit explains too little of the torques (residual %.2f N m, %.0f %% "
        "of them): was the patient relaxed during the motion?",
        out.residual_rms_nm, 100.0 * out.relative_residual);
  } else if (out.gravity_moment_nm.ci95 >
             options.max_gravity_ci_fraction * out.gravity_moment_nm.value) {
    out.refusal = format(
        "the arm's weight is not determined well enough (+-%.1f %% at 95 %%): "
        "move over a wider range",
        100.0 * out.gravity_moment_nm.ci95 / out.gravity_moment_nm.value);
  }
  return out;
}

}  // namespace hybridarm::core
