#include "tractor_coop_core/coop/FormationGeometry.hpp"

#include <algorithm>
#include <cmath>

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop {

namespace {

void requireFinitePoint(const std::string& name, const Eigen::Vector2d& p) {
  requireFinite(name + ".x", p.x());
  requireFinite(name + ".y", p.y());
}

// Unit direction of the pass; rejects passes without a direction.
Eigen::Vector2d passDirection(const Eigen::Vector2d& start, const Eigen::Vector2d& end) {
  requireFinitePoint("pass_start", start);
  requireFinitePoint("pass_end", end);
  const double length = (end - start).norm();
  if (!(length >= 1e-3)) failInput("pass length", formatValue(length), "must be >= 0.001 m");
  return (end - start) / length;
}

// sqrt of a difference that is >= 0 in exact arithmetic (a hypotenuse minus a leg).
double legLength(double hyp_sq, double leg_sq) { return std::sqrt(std::max(0.0, hyp_sq - leg_sq)); }

}  // namespace

FormationGeometry formationGeometry(const Eigen::Vector2d& pass_start, const Eigen::Vector2d& pass_end,
                                    const Eigen::Vector2d& rt1, const Eigen::Vector2d& rt2) {
  const Eigen::Vector2d u = passDirection(pass_start, pass_end);
  requireFinitePoint("rt1", rt1);
  requireFinitePoint("rt2", rt2);
  const Eigen::Vector2d n(-u.y(), u.x());
  const double x0 = pass_start.x(), y0 = pass_start.y(), x0p = pass_end.x(), y0p = pass_end.y();
  const double d3 = (pass_end - pass_start).norm();

  FormationGeometry g;
  // Eq. 13, term by term: line through (x0,y0),(x0',y0') as (y0'-y0) x + (x0-x0') y + (x0' y0 - x0 y0') = 0.
  auto lineDistance = [&](const Eigen::Vector2d& p) {
    return std::abs((y0p - y0) * p.x() + (x0 - x0p) * p.y() + (x0p * y0 - x0 * y0p)) / d3;
  };
  g.L1 = lineDistance(rt1);
  g.L2 = lineDistance(rt2);
  g.l = g.L1 - g.L2;
  g.d = legLength((rt1 - rt2).squaredNorm(), g.l * g.l);
  g.d1 = legLength((rt1 - pass_end).squaredNorm(), g.L1 * g.L1);
  g.d2 = legLength((rt2 - pass_end).squaredNorm(), g.L2 * g.L2);
  g.d3 = d3;

  g.longitudinal = (rt1 - rt2).dot(u);
  g.lateral = (rt1 - rt2).dot(n);
  g.rt1_progress = (rt1 - pass_start).dot(u);
  g.rt1_to_end = d3 - g.rt1_progress;
  g.rt2_to_end = d3 - (rt2 - pass_start).dot(u);
  return g;
}

double signedDistanceToPassEnd(const Eigen::Vector2d& pass_start, const Eigen::Vector2d& pass_end,
                               const Eigen::Vector2d& p) {
  const Eigen::Vector2d u = passDirection(pass_start, pass_end);
  requireFinitePoint("point", p);
  return (pass_end - p).dot(u);
}

}  // namespace tractor_coop
