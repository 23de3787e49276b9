#pragma once
// NRNS's training data from a shortest-path demonstration set (the BC
// agents' set; NRNS's passive walks): each walk's explored nodes (every
// `node_every`-th pose and the last), their features and the ghosts their
// rendered depth gives, then the distance network's graph samples and the
// heads' view-goal pairs, labelled with each train home's geodesic.
#include "agents/nrns/train/NrnsLabels.h"
#include "agents/nrns/train/NrnsSamples.h"
#include "demos/FrameLoader.h"
#include "nav/Geodesic.h"
#include "sim/MotionNoise.h"

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace navbench::nrns {

struct WalkDataConfig {
  size_t node_every = 4;
  /// The walker's odometry (NRNS's noise-trained models see noisy node
  /// positions; labels keep the true ones); seeded per walk from `seed`.
  sim::PoseNoise pose_noise;
  uint64_t seed = 0;
  int depth_width = 160, depth_height = 120;  ///< ghosts' depth renders (the full field of view)
  int workers = 1;
  EgoMapConfig ego;
  GhostConfig ghosts;
  /// Called with (nodes done, nodes) as depth frames are read (a progress line).
  std::function<void(size_t, size_t)> progress;
};

/// The explored nodes of every trajectory of `data`, in trajectory order;
/// `features` holds dim floats per decision of `data` (learn::encodeAll).
std::vector<std::vector<WalkNode>> walkNodes(const demos::DemoFrames& data, const std::vector<float>& features,
                                             size_t dim, const WalkDataConfig& config);

/// The geodesic of every home of `data`, by scene id.
std::map<std::string, std::shared_ptr<const nav::Geodesic>> homeGeodesics(const demos::DemoFrames& data);

/// The distance network's samples of every walk; GraphSample::goal is the
/// trajectory's index (its goal feature's row).
std::vector<GraphSample> graphSamples(const demos::DemoFrames& data, const std::vector<std::vector<WalkNode>>& walks,
                                      const std::map<std::string, std::shared_ptr<const nav::Geodesic>>& geodesics,
                                      const TopoGraphConfig& graph = {});

/// A view and a goal image, labelled: its trajectory's goal, or (within
/// walks) a later view of the same walk, as NRNS pairs frames.
struct PairSample {
  static constexpr size_t kWalkGoal = static_cast<size_t>(-1);
  size_t decision = 0, trajectory = 0;
  size_t goal_decision = kWalkGoal;  ///< the goal view's decision; kWalkGoal: the trajectory's goal image
  PairLabel label;
};
/// Every `every`-th view of each walk with the walk's goal.
std::vector<PairSample> pairSamples(const demos::DemoFrames& data,
                                    const std::map<std::string, std::shared_ptr<const nav::Geodesic>>& geodesics,
                                    size_t every = 5);
/// Every `every`-th view of each walk with every later such view of it
/// (NRNS's pairs: many near-but-not-there negatives), and with the walk's goal.
std::vector<PairSample> walkPairs(const demos::DemoFrames& data,
                                  const std::map<std::string, std::shared_ptr<const nav::Geodesic>>& geodesics,
                                  size_t every = 5);

}  // namespace navbench::nrns
