#include "tractor_coop_core/safety/RectangleZone.hpp"

#include <algorithm>
#include <cmath>

#include "InputChecks.hpp"

namespace tractor_coop {

namespace {

/// Oriented box: centre, unit forward axis (ux, uy), half-lengths along forward and left axes.
struct Box {
  double cx, cy;
  double ux, uy;
  double hx, hy;
};

Box boxFromPose(const Pose2& p, const TractorFootprint& fp) {
  const double c = std::cos(p.yaw);
  const double s = std::sin(p.yaw);
  // base_link is not the zone centre unless l_front == l_rear.
  const double offset = 0.5 * (fp.l_front - fp.l_rear);
  return {p.x + c * offset, p.y + s * offset, c, s, 0.5 * (fp.l_front + fp.l_rear), 0.5 * fp.l_width};
}

Box boxFromZone(const RectangleZone& z, const char* name) {
  z.validate(name);
  const auto& k = z.corners;
  const Eigen::Vector2d fwd = k[0] - k[3];  // rear-right -> front-right
  const Eigen::Vector2d lat = k[1] - k[0];  // front-right -> front-left
  const double len = fwd.norm();
  const Eigen::Vector2d centre = 0.25 * (k[0] + k[1] + k[2] + k[3]);
  return {centre.x(), centre.y(), fwd.x() / len, fwd.y() / len, 0.5 * len, 0.5 * lat.norm()};
}

/// Squared distance from a point (px, py), given in a box's own frame, to that solid box.
inline double pointBoxDist2(double px, double py, double hx, double hy) {
  const double dx = std::max(std::fabs(px) - hx, 0.0);
  const double dy = std::max(std::fabs(py) - hy, 0.0);
  return dx * dx + dy * dy;
}

/// Everything the queries need about B relative to A, from one set of dot products.
struct Relative {
  double tx, ty;  // B's centre in A's frame
  double sx, sy;  // A's centre in B's frame
  double c, s;    // cos and sin of B's yaw relative to A
  // Separating-axis overlaps along A's x, A's y, B's x, B's y; all >= 0 iff the closed boxes intersect.
  double ov[4];
};

inline Relative relative(const Box& a, const Box& b) {
  Relative r;
  const double dx = b.cx - a.cx;
  const double dy = b.cy - a.cy;
  r.tx = dx * a.ux + dy * a.uy;
  r.ty = -dx * a.uy + dy * a.ux;
  r.sx = -(dx * b.ux + dy * b.uy);
  r.sy = -(-dx * b.uy + dy * b.ux);
  r.c = a.ux * b.ux + a.uy * b.uy;
  r.s = a.ux * b.uy - a.uy * b.ux;
  const double ac = std::fabs(r.c);
  const double as = std::fabs(r.s);
  r.ov[0] = a.hx + b.hx * ac + b.hy * as - std::fabs(r.tx);
  r.ov[1] = a.hy + b.hx * as + b.hy * ac - std::fabs(r.ty);
  r.ov[2] = b.hx + a.hx * ac + a.hy * as - std::fabs(r.sx);
  r.ov[3] = b.hy + a.hx * as + a.hy * ac - std::fabs(r.sy);
  return r;
}

inline bool intersects(const Relative& r) {
  return r.ov[0] >= 0.0 && r.ov[1] >= 0.0 && r.ov[2] >= 0.0 && r.ov[3] >= 0.0;
}

/// Minimum distance of disjoint boxes. In 2D the closest pair of two disjoint convex polygons always
/// includes a vertex of one of them, and a vertex's distance to the other (solid) box is exact, so the
/// least of the 8 corner-to-box distances is the exact distance (the paper's 16 segment pairs, reduced).
inline double disjointDistance(const Box& a, const Box& b, const Relative& r) {
  // B's half-axes expressed in A's frame.
  const double bxx = b.hx * r.c, bxy = b.hx * r.s;
  const double byx = -b.hy * r.s, byy = b.hy * r.c;
  // A's half-axes expressed in B's frame (the inverse rotation).
  const double axx = a.hx * r.c, axy = -a.hx * r.s;
  const double ayx = a.hy * r.s, ayy = a.hy * r.c;
  double d2 = pointBoxDist2(r.tx + bxx + byx, r.ty + bxy + byy, a.hx, a.hy);
  d2 = std::min(d2, pointBoxDist2(r.tx + bxx - byx, r.ty + bxy - byy, a.hx, a.hy));
  d2 = std::min(d2, pointBoxDist2(r.tx - bxx + byx, r.ty - bxy + byy, a.hx, a.hy));
  d2 = std::min(d2, pointBoxDist2(r.tx - bxx - byx, r.ty - bxy - byy, a.hx, a.hy));
  d2 = std::min(d2, pointBoxDist2(r.sx + axx + ayx, r.sy + axy + ayy, b.hx, b.hy));
  d2 = std::min(d2, pointBoxDist2(r.sx + axx - ayx, r.sy + axy - ayy, b.hx, b.hy));
  d2 = std::min(d2, pointBoxDist2(r.sx - axx + ayx, r.sy - axy + ayy, b.hx, b.hy));
  d2 = std::min(d2, pointBoxDist2(r.sx - axx - ayx, r.sy - axy - ayy, b.hx, b.hy));
  return std::sqrt(d2);
}

inline double boxDistance(const Box& a, const Box& b) {
  const Relative r = relative(a, b);
  return intersects(r) ? 0.0 : disjointDistance(a, b, r);
}

inline double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

double pointSegmentDist2(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).squaredNorm();
}

}  // namespace

RectangleZone RectangleZone::fromPose(const Pose2& pose, const TractorFootprint& fp) {
  safety_detail::checkPose("pose", pose);
  safety_detail::checkFootprint("footprint", fp);
  const double half_w = 0.5 * fp.l_width;
  // Paper's numbering P1..P4 (Eq. 3) with its x (right) and y (forward) mapped to REP 103 -y and x.
  return RectangleZone{{pose.toMap({fp.l_front, -half_w}), pose.toMap({fp.l_front, half_w}),
                        pose.toMap({-fp.l_rear, half_w}), pose.toMap({-fp.l_rear, -half_w})}};
}

void RectangleZone::validate(const std::string& name) const {
  double max_abs = 0.0;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const Eigen::Vector2d& k = corners[i];
    if (!std::isfinite(k.x()) || !std::isfinite(k.y())) {
      failInput(name + ".corners[" + std::to_string(i) + "]", "(" + formatValue(k.x()) + ", " + formatValue(k.y()) + ")",
                "must be finite");
    }
    max_abs = std::max({max_abs, std::fabs(k.x()), std::fabs(k.y())});
  }
  const Eigen::Vector2d fwd = corners[0] - corners[3];
  const Eigen::Vector2d lat = corners[1] - corners[0];
  const double len = fwd.norm();
  const double wid = lat.norm();
  // Corners carry rounding of order eps * |coordinate|; 1e-9 relative leaves ample room for that.
  const double tol = 1e-9 * (std::max(len, wid) + max_abs);
  const auto fail = [&](const std::string& why) {
    std::string v;
    for (const auto& k : corners) v += (v.empty() ? "(" : ", (") + formatValue(k.x()) + ", " + formatValue(k.y()) + ")";
    failInput(name + ".corners", "[" + v + "]", why);
  };
  if (!(len > tol) || !(wid > tol)) fail("must span a non-zero area");
  if ((corners[0] + corners[2] - corners[1] - corners[3]).norm() > tol || std::fabs(fwd.dot(lat)) > tol * std::max(len, wid)) {
    fail("must be a rectangle");
  }
  if (!(cross(fwd, lat) > 0.0)) fail("must be counter-clockwise");
}

bool RectangleZone::contains(const Eigen::Vector2d& p) const {
  if (!std::isfinite(p.x()) || !std::isfinite(p.y())) {
    failInput("point", "(" + formatValue(p.x()) + ", " + formatValue(p.y()) + ")", "must be finite");
  }
  validate("zone");
  // Counter-clockwise convex polygon: inside or on the boundary iff left of (or on) every edge.
  for (std::size_t i = 0; i < 4; ++i) {
    const Eigen::Vector2d& a = corners[i];
    const Eigen::Vector2d& b = corners[(i + 1) % 4];
    if (cross(b - a, p - a) < 0.0) return false;
  }
  return true;
}

bool rectanglesIntersect(const RectangleZone& a, const RectangleZone& b) {
  return intersects(relative(boxFromZone(a, "zone_a"), boxFromZone(b, "zone_b")));
}

double rectangleDistance(const RectangleZone& a, const RectangleZone& b) {
  return boxDistance(boxFromZone(a, "zone_a"), boxFromZone(b, "zone_b"));
}

double rectanglePenetrationDepth(const RectangleZone& a, const RectangleZone& b) {
  const Relative r = relative(boxFromZone(a, "zone_a"), boxFromZone(b, "zone_b"));
  if (!intersects(r)) return 0.0;
  // For convex polygons the minimum translation is along one of the edge normals: the smallest overlap.
  return std::min({r.ov[0], r.ov[1], r.ov[2], r.ov[3]});
}

double segmentDistance(const Eigen::Vector2d& p0, const Eigen::Vector2d& p1, const Eigen::Vector2d& q0,
                       const Eigen::Vector2d& q1) {
  // Proper crossing: each segment's endpoints lie strictly on opposite sides of the other's line.
  const double d1 = cross(q1 - q0, p0 - q0);
  const double d2 = cross(q1 - q0, p1 - q0);
  const double d3 = cross(p1 - p0, q0 - p0);
  const double d4 = cross(p1 - p0, q1 - p0);
  if (((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0)) && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))) {
    return 0.0;
  }
  // Otherwise f(s,t) of Eq. 9 has its minimum on the border of [0,1]^2 (in 2D an interior stationary
  // point with f > 0 exists only for parallel segments, where the border holds a minimum too), i.e. at
  // an endpoint. Touching and collinear overlap give an endpoint distance of 0 here.
  return std::sqrt(std::min({pointSegmentDist2(p0, q0, q1), pointSegmentDist2(p1, q0, q1), pointSegmentDist2(q0, p0, p1),
                             pointSegmentDist2(q1, p0, p1)}));
}

double rectangleZoneDistance(const Pose2& a, const TractorFootprint& fa, const Pose2& b, const TractorFootprint& fb) {
  safety_detail::checkPose("pose_a", a);
  safety_detail::checkPose("pose_b", b);
  safety_detail::checkFootprint("footprint_a", fa);
  safety_detail::checkFootprint("footprint_b", fb);
  return boxDistance(boxFromPose(a, fa), boxFromPose(b, fb));
}

}  // namespace tractor_coop
