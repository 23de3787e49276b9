#include "core/Error.h"
#include "sim/Pose.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace navbench::sim;

TEST(Pose, YawZeroLooksAlongMinusZ) {
  Pose p;
  EXPECT_NEAR(p.forward().z(), -1.0f, 1e-6f);
  EXPECT_NEAR(p.forward().x(), 0.0f, 1e-6f);
}

TEST(Pose, PositiveYawTurnsLeft) {
  // Seen from above with -Z ahead, left is -X.
  Pose p;
  p.yaw = degToRad(90.0f);
  EXPECT_NEAR(p.forward().x(), -1.0f, 1e-6f);
  EXPECT_NEAR(p.forward().z(), 0.0f, 1e-6f);
}

TEST(Pose, QuaternionRoundTrip) {
  for (float deg : {-170.0f, -90.0f, -15.0f, 0.0f, 30.0f, 135.0f, 179.0f}) {
    Pose p;
    p.yaw = degToRad(deg);
    const auto q = p.quaternionXYZW();
    EXPECT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0f, 1e-6f);
    const Pose back = Pose::fromQuaternion(p.position, q);
    EXPECT_NEAR(wrapAngle(back.yaw - p.yaw), 0.0f, 1e-5f) << deg;
  }
}

TEST(Pose, QuaternionMatchesHabitatConvention) {
  // Habitat: rotation of 90 degrees about +Y is [0, sin(45), 0, cos(45)].
  Pose p;
  p.yaw = degToRad(90.0f);
  const auto q = p.quaternionXYZW();
  EXPECT_NEAR(q[1], std::sqrt(0.5f), 1e-6f);
  EXPECT_NEAR(q[3], std::sqrt(0.5f), 1e-6f);
}

TEST(Pose, WrapAngle) {
  EXPECT_NEAR(wrapAngle(3.0f * kPi), kPi, 1e-5f);
  EXPECT_NEAR(wrapAngle(-kPi / 2 - 2 * kPi), -kPi / 2, 1e-5f);
  EXPECT_NEAR(wrapAngle(0.25f), 0.25f, 1e-6f);
}

TEST(Pose, YawTowards) {
  const Eigen::Vector3f a(0, 0, 0);
  EXPECT_NEAR(yawTowards(a, {0, 0, -2}), 0.0f, 1e-6f);
  EXPECT_NEAR(yawTowards(a, {-1, 0, 0}), kPi / 2, 1e-6f);
}

TEST(Pose, NaNIsRejectedWithMessage) {
  Pose p;
  p.position.y() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(p.isFinite());
  try {
    p.requireFinite("episode 7 start");
    FAIL() << "expected navbench::Error";
  } catch (const navbench::Error& e) {
    EXPECT_NE(std::string(e.what()).find("episode 7 start"), std::string::npos);
  }
  EXPECT_THROW(Pose::fromQuaternion({0, 0, 0}, {0, 0, 0, 0}), navbench::Error);
}
