#pragma once
// One image-goal navigation episode in NRNS's terms: a start pose, a goal pose
// (the goal image is rendered there), the geodesic length between them, and
// the split it belongs to (path type x difficulty). Positions are meters in
// Habitat's frame (Y up, feet on the floor); rotations are quaternions
// [x, y, z, w] as stored in episode files.
#include "core/Split.h"
#include "sim/Pose.h"

#include <array>
#include <optional>
#include <string>

namespace navbench::episodes {

using navbench::Difficulty;
using navbench::PathType;

/// One of the six dataset splits.
struct Split {
  PathType path_type = PathType::Straight;
  Difficulty difficulty = Difficulty::Easy;

  /// "straight/easy" etc.
  std::string name() const;
  /// 0..5 in the order of kAllSplits (straight easy, medium, hard, curved ...).
  int index() const { return static_cast<int>(path_type) * 3 + static_cast<int>(difficulty); }
  bool operator==(const Split& o) const {
    return path_type == o.path_type && difficulty == o.difficulty;
  }
  bool operator!=(const Split& o) const { return !(*this == o); }
};

/// Every split, straight before curved, easy before hard.
constexpr std::array<Split, 6> kAllSplits = {{
    {PathType::Straight, Difficulty::Easy},
    {PathType::Straight, Difficulty::Medium},
    {PathType::Straight, Difficulty::Hard},
    {PathType::Curved, Difficulty::Easy},
    {PathType::Curved, Difficulty::Medium},
    {PathType::Curved, Difficulty::Hard},
}};

/// NRNS's classification thresholds (generate_test_instances.py).
struct ClassificationRules {
  double min_geodesic = 1.5;          ///< meters; shorter episodes are rejected
  double medium_from = 3.0;           ///< meters; easy is [min_geodesic, medium_from)
  double hard_from = 5.0;             ///< meters; medium is [medium_from, hard_from)
  double max_geodesic = 10.0;         ///< meters; hard is [hard_from, max_geodesic]
  double straight_max_ratio = 1.2;    ///< straight needs geodesic/euclidean < this
  double straight_max_heading_deg = 35.0;  ///< and a heading change <= this (degrees)
};

/// Difficulty of an episode whose geodesic length is `geodesic` meters, or
/// nullopt when it lies outside [min_geodesic, max_geodesic] (or is not finite).
std::optional<Difficulty> difficultyFor(double geodesic, const ClassificationRules& rules = {});

/// Straight iff geodesic/euclidean < straight_max_ratio and the heading
/// difference between start and goal rotation is <= straight_max_heading_deg.
/// `ratio` is geodesic / euclidean; `heading_difference_deg` in [0, 180].
PathType pathTypeFor(double ratio, double heading_difference_deg,
                     const ClassificationRules& rules = {});

/// Geodesic/euclidean ratio as NRNS computes it (euclidean + 1e-5 guards
/// against division by zero). Meters in, unitless out.
double distanceRatio(double geodesic, double euclidean);

/// Absolute heading difference of two yaws in degrees, in [0, 180].
double headingDifferenceDeg(double yaw_a, double yaw_b);

/// Heading (yaw about +Y, radians, 0 looks along -Z) of a quaternion [x,y,z,w];
/// throws navbench::Error for a zero or non-finite quaternion.
double yawOfQuaternion(const std::array<double, 4>& xyzw);
/// Quaternion [x, y, z, w] of a pure yaw rotation (radians).
std::array<double, 4> quaternionOfYaw(double yaw);

/// A position + rotation as stored in files (double precision, so values read
/// from other tools' files round-trip exactly).
struct StoredPose {
  std::array<double, 3> position{0.0, 0.0, 0.0};  ///< meters [x, y, z]
  std::array<double, 4> rotation{0.0, 0.0, 0.0, 1.0};  ///< quaternion [x, y, z, w]

  /// As a simulator pose (float, yaw from the quaternion).
  sim::Pose toPose() const;
  /// From a simulator pose.
  static StoredPose fromPose(const sim::Pose& pose);
  bool operator==(const StoredPose& o) const {
    return position == o.position && rotation == o.rotation;
  }
};

struct Episode {
  /// Scene as written in the file ("test_03.glb", NRNS's "gibson/Foo.glb");
  /// resolved against a scene directory by resolveScenePath().
  std::string scene_id;
  /// Unique within its split file (NRNS restarts numbering in every file).
  std::string episode_id;
  StoredPose start;
  StoredPose goal;
  /// Geodesic distance start -> goal in meters (SPL's l).
  double length_shortest = 0.0;
  PathType path_type = PathType::Straight;
  Difficulty difficulty = Difficulty::Easy;
  /// For episodes generated here from a sampled start: the pose the
  /// shortest-path follower had 10 actions along the path (NRNS's "easy"
  /// start). Stored under "info" in files; absent in NRNS's own files.
  std::optional<StoredPose> easy_start;

  Split split() const { return {path_type, difficulty}; }
  /// Straight-line 3-D distance start -> goal (meters).
  double euclideanDistance() const;
  /// Heading difference start -> goal rotation in degrees, [0, 180].
  double headingDifferenceDeg() const;
  bool operator==(const Episode& o) const;
  bool operator!=(const Episode& o) const { return !(*this == o); }
};

}  // namespace navbench::episodes
