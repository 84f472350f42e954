#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_gnss/GnssPoseConverter.hpp"
#include "tractor_coop_gnss/SimulatedReceiver.hpp"

namespace tractor_coop_gnss {
namespace {

constexpr double kDeg = M_PI / 180.0;

GnssInputOptions options(double map_yaw_deg = 0.0) {
  GnssInputOptions o;
  o.datum_latitude_deg = 35.0;  // a field in Hokkaido-ish latitudes
  o.datum_longitude_deg = 141.0;
  o.datum_altitude = 20.0;
  o.map_yaw = map_yaw_deg * kDeg;
  o.antenna_offset = Eigen::Vector3d(0.9, 0.0, 2.62);
  o.recover_epochs = 3;
  return o;
}

Eigen::Quaterniond rpy(double roll, double pitch, double yaw) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
}

// The receiver's and IMU's view of a tractor whose base_link is at `base` (map) with attitude
// `base_in_map`: the antenna position in geodetic coordinates and the IMU orientation in ENU.
struct Truth {
  FixSample fix;
  ImuSample imu;
};

Truth sense(const GnssPoseConverter& c, const Eigen::Vector3d& base, const Eigen::Quaterniond& base_in_map, double t,
            int status = 2) {
  const Eigen::Vector3d antenna = base + base_in_map * c.options().antenna_offset;
  const Eigen::Vector3d geo = c.toGeodetic(antenna);
  Truth s;
  s.fix.stamp = t;
  s.fix.status = status;
  s.fix.latitude_deg = geo.x();
  s.fix.longitude_deg = geo.y();
  s.fix.altitude = geo.z();
  const Eigen::Quaterniond enu_from_map(Eigen::AngleAxisd(c.options().map_yaw, Eigen::Vector3d::UnitZ()));
  s.imu.stamp = t;
  s.imu.orientation = enu_from_map * base_in_map;
  return s;
}

PoseResult feed(GnssPoseConverter& c, const Truth& s) {
  c.onImu(s.imu);
  return c.onFix(s.fix);
}

TEST(GnssPoseConverter, DatumIsTheMapOriginAndLongitudeOnTheEquatorGivesMetresEast) {
  GnssPoseConverter c(options());
  EXPECT_LT(c.toMap(35.0, 141.0, 20.0).norm(), 1e-9);
  GnssInputOptions eq = options();
  eq.datum_latitude_deg = 0.0;
  eq.datum_longitude_deg = 0.0;
  eq.datum_altitude = 0.0;
  GnssPoseConverter e(eq);
  // WGS84 equatorial radius 6378137 m: 0.001 deg of longitude is 111.3195 m along the equator.
  const Eigen::Vector3d p = e.toMap(0.0, 0.001, 0.0);
  EXPECT_NEAR(p.x(), 111.3195, 1e-3);
  EXPECT_NEAR(p.y(), 0.0, 1e-6);
  EXPECT_NEAR(p.z(), -0.00097, 1e-4);  // the tangent plane rises above the curved Earth: x^2 / 2R
}

TEST(GnssPoseConverter, MapYawRotatesEnuIntoTheRowDirection) {
  // Rows run north: map x = north, map y (left) = west.
  GnssPoseConverter c(options(90.0));
  const Eigen::Vector3d north = c.toMap(35.001, 141.0, 20.0);
  EXPECT_NEAR(north.x(), 110.95, 0.05);  // one millidegree of latitude at 35 deg
  EXPECT_NEAR(north.y(), 0.0, 1e-6);
  const Eigen::Vector3d east = c.toMap(35.0, 141.001, 20.0);
  EXPECT_NEAR(east.x(), 0.0, 1e-3);  // a parallel curves 0.46 mm poleward off the tangent plane in 91 m
  EXPECT_NEAR(east.y(), -91.29, 0.05);  // cos(35 deg) * 111.45 m, to the right of the rows
}

TEST(GnssPoseConverter, ToGeodeticInvertsToMap) {
  GnssPoseConverter c(options(-37.5));
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(512.25, -80.5, 3.0),
                                  Eigen::Vector3d(-1200.0, 950.0, -4.0)}) {
    const Eigen::Vector3d geo = c.toGeodetic(p);
    EXPECT_LT((c.toMap(geo.x(), geo.y(), geo.z()) - p).norm(), 1e-6) << p.transpose();
  }
}

TEST(GnssPoseConverter, RemovesTheAntennaLeverArmAtAnyHeading) {
  for (double map_yaw_deg : {0.0, 25.0, -140.0}) {
    GnssPoseConverter c(options(map_yaw_deg));
    const Eigen::Vector3d base(40.0, 7.7, 0.0);
    PoseResult r;
    for (int k = 0; k < 3; ++k) r = feed(c, sense(c, base, rpy(0, 0, 30.0 * kDeg), 0.1 * k));
    ASSERT_FALSE(r.degraded) << r.reason;
    EXPECT_LT((r.position - base).norm(), 1e-4) << "map yaw " << map_yaw_deg;
    EXPECT_NEAR(r.yaw, 30.0 * kDeg, 1e-9);
    // The antenna itself sits 0.9 m ahead along the heading.
    EXPECT_NEAR((r.antenna - base).head<2>().norm(), 0.9, 1e-4);
  }
}

TEST(GnssPoseConverter, UsesRollForTheMastOnASlope) {
  GnssPoseConverter c(options());
  const Eigen::Vector3d base(10.0, 20.0, 1.0);
  const Eigen::Quaterniond tilted = rpy(5.0 * kDeg, -2.0 * kDeg, 90.0 * kDeg);
  PoseResult r;
  for (int k = 0; k < 3; ++k) r = feed(c, sense(c, base, tilted, 0.1 * k));
  ASSERT_FALSE(r.degraded) << r.reason;
  EXPECT_LT((r.position - base).norm(), 1e-4);
  // A planar correction (heading only) would be off by the mast's lean: 2.62 m * sin(5 deg) = 0.23 m.
  const Eigen::Vector3d planar = r.antenna - rpy(0, 0, r.yaw) * c.options().antenna_offset;
  EXPECT_GT((planar - base).head<2>().norm(), 0.2);
}

TEST(GnssPoseConverter, ImuMountingYawIsCorrected) {
  GnssInputOptions o = options(20.0);
  o.imu_yaw_offset = 3.0 * kDeg;  // the IMU points 3 deg left of the tractor's x axis
  GnssPoseConverter c(o);
  const Eigen::Quaterniond imu_enu = rpy(0, 0, 53.0 * kDeg);  // IMU yaw 53 deg from east
  const Eigen::Quaterniond base = c.toMapOrientation(imu_enu);
  const Eigen::Vector3d x = base * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(std::atan2(x.y(), x.x()), 30.0 * kDeg, 1e-9);  // 53 - 3 - 20
}

TEST(GnssPoseConverter, NeedsRecoverEpochsGoodFixesAtStart) {
  GnssPoseConverter c(options());
  const Eigen::Vector3d base(0, 0, 0);
  PoseResult r = feed(c, sense(c, base, rpy(0, 0, 0), 0.0));
  EXPECT_TRUE(r.degraded);
  EXPECT_NE(r.reason.find("recovering"), std::string::npos) << r.reason;
  r = feed(c, sense(c, base, rpy(0, 0, 0), 0.1));
  EXPECT_TRUE(r.degraded);
  r = feed(c, sense(c, base, rpy(0, 0, 0), 0.2));
  EXPECT_FALSE(r.degraded) << r.reason;
}

TEST(GnssPoseConverter, RtkFixLostDegradesAndTheReturnRecovers) {
  GnssPoseConverter c(options());
  Eigen::Vector3d base(0, 0, 0);
  double t = 0.0;
  for (int k = 0; k < 3; ++k, t += 0.1) EXPECT_EQ(k == 2, !feed(c, sense(c, base, rpy(0, 0, 0), t)).degraded);
  for (int status : {1, 0, -1}) {  // float / SBAS, single point, no fix
    const PoseResult r = feed(c, sense(c, base, rpy(0, 0, 0), t, status));
    t += 0.1;
    EXPECT_TRUE(r.degraded) << status;
    EXPECT_NE(r.reason.find("RTK fix lost"), std::string::npos) << r.reason;
  }
  // Fix back (the tractor stood still): good again after recover_epochs fixes, not before.
  EXPECT_TRUE(feed(c, sense(c, base, rpy(0, 0, 0), t)).degraded);
  EXPECT_TRUE(feed(c, sense(c, base, rpy(0, 0, 0), t + 0.1)).degraded);
  EXPECT_FALSE(feed(c, sense(c, base, rpy(0, 0, 0), t + 0.2)).degraded);
  EXPECT_EQ(c.fixesDegraded(), 3u);  // the three rejected fixes; recovering epochs are not rejections
}

TEST(GnssPoseConverter, JumpOfSeveralMetresDegradesMotionDoesNot) {
  GnssPoseConverter c(options());
  double t = 0.0;
  Eigen::Vector3d base(0, 0, 0);
  const double v = 1.0;  // m/s along x
  PoseResult r;
  for (int k = 0; k < 10; ++k, t += 0.1) {
    base.x() += v * 0.1;
    r = feed(c, sense(c, base, rpy(0, 0, 0), t));
  }
  ASSERT_FALSE(r.degraded) << r.reason;
  // A 4 m sideways jump in one epoch (wrong ambiguity fix): far beyond 5 m/s * 0.1 s + 0.5 m.
  base.x() += v * 0.1;
  r = feed(c, sense(c, base + Eigen::Vector3d(0, 4.0, 0), rpy(0, 0, 0), t));
  t += 0.1;
  EXPECT_TRUE(r.degraded);
  EXPECT_NE(r.reason.find("jumped"), std::string::npos) << r.reason;
  // Back on the true track: recovers after recover_epochs (3) good fixes.
  int degraded = 0;
  for (int k = 0; k < 5; ++k, t += 0.1) {
    base.x() += v * 0.1;
    if (feed(c, sense(c, base, rpy(0, 0, 0), t)).degraded) ++degraded;
  }
  EXPECT_EQ(degraded, 2);
}

TEST(GnssPoseConverter, JumpThatPersistsStaysRejectedWhileTheTractorIsHeld) {
  // The allowance grows with dt only up to max_held_travel (4 m): a wrong fix 5 m aside that stays
  // for 10 s is never taken for motion; the true position afterwards is accepted again.
  GnssPoseConverter c(options());
  double t = 0.0;
  const Eigen::Vector3d base(2.0, 1.0, 0.0);
  PoseResult r;
  for (int k = 0; k < 5; ++k, t += 0.1) r = feed(c, sense(c, base, rpy(0, 0, 0), t));
  ASSERT_FALSE(r.degraded) << r.reason;
  int accepted = 0;
  for (int k = 0; k < 100; ++k, t += 0.1) {
    r = feed(c, sense(c, base + Eigen::Vector3d(0, 5.0, 0), rpy(0, 0, 0), t));
    if (!r.degraded) ++accepted;
  }
  EXPECT_EQ(accepted, 0);
  EXPECT_NE(r.reason.find("jumped"), std::string::npos) << r.reason;
  for (int k = 0; k < 3; ++k, t += 0.1) r = feed(c, sense(c, base, rpy(0, 0, 0), t));
  EXPECT_FALSE(r.degraded) << r.reason;
}

TEST(SimulatedReceiver, ReadingsGiveThePoseBackThroughTheConverter) {
  for (double map_yaw_deg : {0.0, 72.0, -130.0}) {
    GnssInputOptions o = options(map_yaw_deg);
    o.imu_yaw_offset = 3.0 * kDeg;
    GnssPoseConverter c(o);
    PoseResult r;
    for (int k = 0; k < 5; ++k) {
      const double x = 120.0 + 0.1 * k, y = -35.0, yaw = 2.5;
      const ReceiverReading s = simulateReceiver(c, x, y, yaw, 0.1 * k, 0.02, ReceiverFault{});
      c.onImu(s.imu);
      r = c.onFix(s.fix);
      EXPECT_EQ(s.fix.status, 2);
      EXPECT_NEAR(std::sqrt(s.fix.variance_east), 0.02, 1e-12);
      if (k < 2) continue;  // recovering at start
      ASSERT_FALSE(r.degraded) << r.reason;
      EXPECT_NEAR(r.position.x(), x, 1e-6);
      EXPECT_NEAR(r.position.y(), y, 1e-6);
      EXPECT_NEAR(r.position.z(), 0.0, 1e-6);
      EXPECT_NEAR(std::remainder(r.yaw - yaw, 2.0 * M_PI), 0.0, 1e-9);
    }
  }
}

TEST(SimulatedReceiver, FaultsAreWhatTheConverterRejects) {
  GnssPoseConverter c(options(72.0));
  PoseResult r;
  double t = 0.0;
  for (int k = 0; k < 5; ++k, t += 0.1) {
    const ReceiverReading s = simulateReceiver(c, 10.0, 5.0, 0.3, t, 0.02, ReceiverFault{});
    c.onImu(s.imu);
    r = c.onFix(s.fix);
  }
  ASSERT_FALSE(r.degraded) << r.reason;
  ReceiverFault lost;
  lost.fix_status = 0;
  ReceiverReading s = simulateReceiver(c, 10.0, 5.0, 0.3, t, 0.02, lost);
  c.onImu(s.imu);
  r = c.onFix(s.fix);
  EXPECT_TRUE(r.degraded);
  EXPECT_NE(r.reason.find("RTK fix lost"), std::string::npos) << r.reason;
  ReceiverFault jump;
  jump.offset = Eigen::Vector3d(0.0, 5.0, 0.0);
  s = simulateReceiver(c, 10.0, 5.0, 0.3, t + 0.1, 0.02, jump);
  c.onImu(s.imu);
  r = c.onFix(s.fix);
  EXPECT_TRUE(r.degraded);
  EXPECT_NE(r.reason.find("jumped"), std::string::npos) << r.reason;
  // The antenna moved by exactly the offset.
  EXPECT_NEAR((c.toMap(s.fix.latitude_deg, s.fix.longitude_deg, s.fix.altitude) -
               (Eigen::Vector3d(10.0, 5.0, 0.0) + Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                                                     c.options().antenna_offset))
                  .norm(),
              5.0, 1e-6);
}

TEST(GnssPoseConverter, PoorCovarianceOrStaleImuDegrades) {
  GnssPoseConverter c(options());
  Truth s = sense(c, Eigen::Vector3d(1, 2, 0), rpy(0, 0, 0), 0.0);
  for (int k = 0; k < 3; ++k) {
    s.fix.stamp = s.imu.stamp = 0.1 * k;
    feed(c, s);
  }
  s.fix.stamp = s.imu.stamp = 0.3;
  s.fix.covariance_known = true;
  s.fix.variance_east = s.fix.variance_north = 0.3 * 0.3;  // RTK float quality
  PoseResult r = feed(c, s);
  EXPECT_TRUE(r.degraded);
  EXPECT_NE(r.reason.find("horizontal std"), std::string::npos) << r.reason;

  GnssPoseConverter d(options());
  Truth u = sense(d, Eigen::Vector3d(1, 2, 0), rpy(0, 0, 0), 0.0);
  EXPECT_NE(d.onFix(u.fix).reason.find("no IMU"), std::string::npos);
  d.onImu(u.imu);
  u.fix.stamp = 2.0;  // IMU silent for 2 s
  r = d.onFix(u.fix);
  EXPECT_TRUE(r.degraded);
  EXPECT_NE(r.reason.find("IMU"), std::string::npos) << r.reason;
  u.fix.latitude_deg = std::nan("");
  EXPECT_TRUE(d.onFix(u.fix).degraded);
}

TEST(GnssInputOptions, ShippedFieldDatumAndTractorConfigsLoad) {
  const std::string repo = TRACTOR_COOP_REPO_DIR;
  for (const char* tractor : {"rt1", "rt2"}) {
    const auto o = GnssInputOptions::fromYaml(tractor_coop::YamlReader::fromFile(repo + "/config/field/datum.yaml"),
                                              tractor_coop::YamlReader::fromFile(repo + "/config/tractors/" + tractor + ".yaml"));
    EXPECT_EQ(o.min_fix_status, 2);
    EXPECT_GT(o.antenna_offset.z(), 1.0);
    GnssPoseConverter c(o);  // constructs (validated)
  }
}

std::string errorOf(const std::string& datum_yaml) {
  const tractor_coop::YamlReader tractor(YAML::Load("gnss: {antenna_offset: [0.9, 0.0, 2.62]}"), "");
  try {
    GnssInputOptions::fromYaml(tractor_coop::YamlReader(YAML::Load(datum_yaml), ""), tractor);
  } catch (const tractor_coop::InvalidInput& e) {
    return e.what();
  }
  return "";
}

TEST(GnssInputOptions, BadValuesAreErrorsNamingTheKey) {
  const std::string ok = "{latitude_deg: 43.0, longitude_deg: 141.3, altitude: 15.0}";
  EXPECT_EQ(errorOf("gnss_input: {datum: " + ok + ", map_yaw_deg: 12.0}"), "");
  EXPECT_NE(errorOf("gnss_input: {datum: {latitude_deg: 95.0, longitude_deg: 141.3, altitude: 15.0}, map_yaw_deg: 0}")
                .find("gnss_input.datum.latitude_deg"),
            std::string::npos);
  EXPECT_NE(errorOf("gnss_input: {datum: {latitude_deg: 43.0, altitude: 15.0}, map_yaw_deg: 0}").find("longitude_deg"),
            std::string::npos);
  EXPECT_NE(errorOf("gnss_input: {datum: " + ok + ", map_yaw_deg: .nan}").find("gnss_input.map_yaw_deg"),
            std::string::npos);
  EXPECT_NE(errorOf("gnss_input: {datum: " + ok + ", map_yaw_deg: 0, min_fix_status: 3}").find("min_fix_status"),
            std::string::npos);
  EXPECT_NE(errorOf("gnss_input: {datum: " + ok + ", map_yaw_deg: 0, max_jump: 0}").find("gnss_input.max_jump"),
            std::string::npos);
  EXPECT_NE(errorOf("gnss_input: {datum: " + ok + ", map_yaw_deg: 0, max_jmup: 1}").find("max_jmup"),
            std::string::npos);
  EXPECT_NE(errorOf("gnss_input: {map_yaw_deg: 0}").find("gnss_input.datum"), std::string::npos);
}

}  // namespace
}  // namespace tractor_coop_gnss
