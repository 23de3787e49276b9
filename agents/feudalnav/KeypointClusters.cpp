#include "agents/feudalnav/KeypointClusters.h"

#include "core/Error.h"

#include <cmath>
#include <map>

namespace navbench::feudalnav {

KeypointClusters::KeypointClusters(double alpha, std::vector<size_t> centres)
    : alpha_(alpha), centres_(std::move(centres)) {
  if (!(alpha >= 0.0 && alpha <= 1.0)) fail("KeypointClusters: alpha {} (want in [0, 1])", alpha);
}

int KeypointClusters::add(size_t frame, const ClusterConfidence& confidence) {
  int best = -1;
  double best_c = -1.0;
  for (size_t k = 0; k < centres_.size(); ++k) {
    const double c = confidence(frame, centres_[k]);
    if (c > best_c) {
      best_c = c;
      best = static_cast<int>(k);
    }
  }
  if (best < 0 || best_c < alpha_) {
    best = static_cast<int>(centres_.size());
    centres_.push_back(frame);
  }
  frames_.push_back(frame);
  cluster_of_.push_back(best);
  return best;
}

KeypointClusters clusterSequence(const std::vector<perception::Features>& sequence, const perception::KeypointMatcher& matcher, double alpha) {
  KeypointClusters clusters(alpha);
  const ClusterConfidence conf = [&](size_t frame, size_t centre) {
    // Confidences below alpha never decide anything: skip their geometry.
    return matcher.match(sequence[frame], sequence[centre], alpha).confidence;
  };
  for (size_t i = 0; i < sequence.size(); ++i) clusters.add(i, conf);
  return clusters;
}

ClusterPurity clusterPurity(const std::vector<int>& cluster_of, const std::vector<sim::Pose>& poses, double max_meters,
                            double max_radians) {
  if (cluster_of.size() != poses.size())
    fail("clusterPurity: {} cluster ids for {} poses", cluster_of.size(), poses.size());
  std::map<int, std::vector<size_t>> members;
  for (size_t i = 0; i < cluster_of.size(); ++i) members[cluster_of[i]].push_back(i);
  ClusterPurity p;
  for (const auto& [id, frames] : members) {
    for (size_t x = 0; x < frames.size(); ++x) {
      for (size_t y = x + 1; y < frames.size(); ++y) {
        const sim::Pose& a = poses[frames[x]];
        const sim::Pose& b = poses[frames[y]];
        const double turn = std::abs(std::remainder(static_cast<double>(a.yaw) - b.yaw, 2.0 * M_PI));
        const bool far = (a.position - b.position).norm() > max_meters, turned = turn > max_radians;
        ++p.pairs;
        p.close += !far && !turned;
        p.too_far += far;
        p.turned += turned;
      }
    }
  }
  return p;
}

}  // namespace navbench::feudalnav
