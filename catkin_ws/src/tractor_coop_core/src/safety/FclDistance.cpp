#include "tractor_coop_core/safety/FclDistance.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/distance.h>

#include <cmath>

#include "InputChecks.hpp"

namespace tractor_coop {

namespace {

/// Box transform: the zone centre (offset from base_link along the heading) and the yaw about z.
fcl::Transform3d zoneTransform(const Pose2& p, const TractorFootprint& fp) {
  const double offset = 0.5 * (fp.l_front - fp.l_rear);
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.linear() = fcl::AngleAxisd(p.yaw, fcl::Vector3d::UnitZ()).toRotationMatrix();
  tf.translation() << p.x + std::cos(p.yaw) * offset, p.y + std::sin(p.yaw) * offset, 0.0;
  return tf;
}

}  // namespace

double fclRectangleDistance(const Pose2& a, const TractorFootprint& fa, const Pose2& b, const TractorFootprint& fb) {
  return fclRectangleDistance(a, fa, b, fb, FclSolver::Indep);
}

double fclRectangleDistance(const Pose2& a, const TractorFootprint& fa, const Pose2& b, const TractorFootprint& fb,
                            FclSolver solver) {
  safety_detail::checkPose("pose_a", a);
  safety_detail::checkPose("pose_b", b);
  safety_detail::checkFootprint("footprint_a", fa);
  safety_detail::checkFootprint("footprint_b", fb);
  // Equal heights at z = 0, so the 3D distance is the planar one.
  const fcl::Boxd box_a(fa.l_front + fa.l_rear, fa.l_width, 1.0);
  const fcl::Boxd box_b(fb.l_front + fb.l_rear, fb.l_width, 1.0);
  fcl::DistanceRequestd request;
  request.gjk_solver_type = solver == FclSolver::Indep ? fcl::GST_INDEP : fcl::GST_LIBCCD;
  fcl::DistanceResultd result;
  fcl::distance(&box_a, zoneTransform(a, fa), &box_b, zoneTransform(b, fb), request, result);
  // FCL reports -1 when the boxes touch or overlap; our distances are 0 then.
  return result.min_distance < 0.0 ? 0.0 : result.min_distance;
}

}  // namespace tractor_coop
