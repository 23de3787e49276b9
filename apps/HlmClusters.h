#pragma once
// `navbench hlm clusters` as a function, for `navbench train hlm`'s first
// stage: FeudalNav's keypoint clusters of a demonstration set
// (agents/feudalnav/KeypointClusters.h), scored against the simulator's
// poses, written to OUT/clusters.json.
#include <string>
#include <vector>

namespace navbench::app {

struct ClustersOptions {
  std::string demos, scenes, out, detector = "orb";
  double alpha = -1.0;  ///< < 0: the detector's calibrated alpha
  std::vector<double> alphas = {0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.9};
  bool calibrate = false, share = false, json = false;
  bool quiet = false;  ///< print nothing on stdout (progress still goes to stderr)
  int width = 320, height = 240, max_features = 1024, limit = 0, homes = 0, threads = 0;
};

/// Clusters the set and writes clusters.json; returns its path. Throws
/// navbench::Error for bad options or data.
std::string clusterDemos(const ClustersOptions& options);

}  // namespace navbench::app
