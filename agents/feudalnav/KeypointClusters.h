#pragma once
// The high-level manager's clusters of a trajectory's frames (FeudalNav §3),
// built online: the first frame is a centre; each later frame joins the
// centre it matches with the highest confidence when that is >= alpha, and
// otherwise becomes a new centre. Centres never move. Starting from the
// centres of a home's earlier trajectories shares them across the home (the
// paper builds clusters "per environment").
#include "perception/KeypointMatcher.h"
#include "sim/Pose.h"

#include <cstddef>
#include <functional>
#include <vector>

namespace navbench::feudalnav {

/// Confidence in [0, 1] that `frame` shows the place of the centre frame
/// `centre` (ids chosen by the caller), e.g. KeypointMatcher's.
using ClusterConfidence = std::function<double(size_t frame, size_t centre)>;

class KeypointClusters {
 public:
  /// alpha in [0, 1] (else navbench::Error); `centres` are existing centres'
  /// frame ids, cluster ids 0..n-1 in that order.
  explicit KeypointClusters(double alpha, std::vector<size_t> centres = {});

  /// Clusters `frame` and returns its cluster id. Asks `confidence` once per
  /// centre; ties go to the older centre.
  int add(size_t frame, const ClusterConfidence& confidence);

  double alpha() const { return alpha_; }
  /// Frame id of each cluster's centre, by cluster id.
  const std::vector<size_t>& centres() const { return centres_; }
  /// The frames added, in order, and the cluster id of each.
  const std::vector<size_t>& frames() const { return frames_; }
  const std::vector<int>& clusterOf() const { return cluster_of_; }

 private:
  double alpha_;
  std::vector<size_t> centres_;
  std::vector<size_t> frames_;
  std::vector<int> cluster_of_;
};

/// Clusters `sequence` in order with `matcher`'s confidence (its
/// min_confidence = alpha, which changes no decision); frame ids are
/// indices into `sequence`.
KeypointClusters clusterSequence(const std::vector<perception::Features>& sequence, const perception::KeypointMatcher& matcher, double alpha);

/// How close the frames that share a cluster are: over every unordered pair
/// of distinct frames with the same cluster id, those whose positions lie
/// within `max_meters` (3-D) and whose yaws within `max_radians` (wrapped).
struct ClusterPurity {
  long long pairs = 0;
  long long close = 0;
  long long too_far = 0;     ///< pairs farther apart than max_meters (whatever their turn)
  long long turned = 0;      ///< pairs turned more than max_radians (whatever their distance)
  /// close / pairs; 1 when there are no pairs.
  double purity() const { return pairs ? static_cast<double>(close) / static_cast<double>(pairs) : 1.0; }
};

/// `cluster_of[i]` and `poses[i]` describe frame i (same length, else
/// navbench::Error).
ClusterPurity clusterPurity(const std::vector<int>& cluster_of, const std::vector<sim::Pose>& poses,
                            double max_meters = 1.5, double max_radians = 0.7853981633974483);

}  // namespace navbench::feudalnav
