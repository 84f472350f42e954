#include "tractor_coop_gnss/SimulatedReceiver.hpp"

#include <Eigen/Geometry>

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop_gnss {

ReceiverReading simulateReceiver(const GnssPoseConverter& converter, double x, double y, double yaw, double stamp,
                                 double horizontal_std, const ReceiverFault& fault) {
  tractor_coop::requireFinite("pose.x", x);
  tractor_coop::requireFinite("pose.y", y);
  tractor_coop::requireFinite("pose.yaw", yaw);
  tractor_coop::requireFinite("horizontal_std", horizontal_std);
  const GnssInputOptions& o = converter.options();
  const Eigen::Quaterniond base_in_map(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  const Eigen::Vector3d antenna = Eigen::Vector3d(x, y, 0.0) + base_in_map * o.antenna_offset + fault.offset;
  const Eigen::Vector3d geo = converter.toGeodetic(antenna);
  ReceiverReading r;
  r.fix.stamp = stamp;
  r.fix.status = fault.fix_status;
  r.fix.latitude_deg = geo.x();
  r.fix.longitude_deg = geo.y();
  r.fix.altitude = geo.z();
  r.fix.covariance_known = true;
  r.fix.variance_east = horizontal_std * horizontal_std;
  r.fix.variance_north = horizontal_std * horizontal_std;
  // IMU x axis = base_link x turned by the mounting yaw; ENU = map turned by map_yaw.
  const Eigen::Quaterniond enu_from_map(Eigen::AngleAxisd(o.map_yaw, Eigen::Vector3d::UnitZ()));
  const Eigen::Quaterniond base_from_imu(Eigen::AngleAxisd(o.imu_yaw_offset, Eigen::Vector3d::UnitZ()));
  r.imu.stamp = stamp;
  r.imu.orientation = (enu_from_map * base_in_map * base_from_imu).normalized();
  return r;
}

}  // namespace tractor_coop_gnss
