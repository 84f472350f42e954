#pragma once

#include <Eigen/Core>

#include "tractor_coop_gnss/GnssPoseConverter.hpp"

namespace tractor_coop_gnss {

/// Faults a simulated receiver can be told to show (gnss_sim's fault inputs).
struct ReceiverFault {
  /// sensor_msgs/NavSatStatus status reported: 2 (GBAS_FIX) is RTK fixed, 0 a plain fix (RTK lost),
  /// -1 no fix.
  int fix_status = 2;
  /// Added to the antenna position in the map frame, m: a position jump (wrong ambiguity fix).
  Eigen::Vector3d offset{0.0, 0.0, 0.0};
};

/// What a receiver and IMU on the tractor would report (a NavSatFix and an Imu as plain values).
struct ReceiverReading {
  FixSample fix;
  ImuSample imu;
};

/// The inverse of GnssPoseConverter: the readings of an RTK receiver and IMU on a tractor whose
/// base_link is at (x, y) with heading `yaw` in the map frame (level ground): the antenna
/// (converter's antenna offset) in WGS84 around the converter's datum, the base_link attitude in
/// ENU, the covariance of `horizontal_std` (m, per axis) and the fault applied. Fed to the same
/// converter, a fault-free reading gives the pose back (to micrometres).
ReceiverReading simulateReceiver(const GnssPoseConverter& converter, double x, double y, double yaw, double stamp,
                                 double horizontal_std, const ReceiverFault& fault);

}  // namespace tractor_coop_gnss
