#pragma once
// FeudalNav's high-level manager clusters of a demonstration set (`navbench
// hlm clusters`, and `train hlm`'s first stage): every decision's frame
// re-rendered, keypoint-matched and clustered (KeypointClusters.h), the
// clusters' purity scored against the simulator's poses, and the set's
// clusters.json written; the file read back (ClustersFile: the only code that
// knows its keys); and the matcher's speed on a set's frames (`bench
// hlm-match`). Torch-free.
#include "demos/FrameLoader.h"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace navbench::feudalnav {

struct ClustersOptions {
  std::string demos, scenes, out, detector = "orb";
  double alpha = -1.0;  ///< < 0: the detector's calibrated alpha
  std::vector<double> alphas = {0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.9};
  bool calibrate = false, share = false, json = false;
  bool quiet = false;  ///< print nothing on stdout (progress still goes to stderr)
  int width = 320, height = 240, max_features = 1024, limit = 0, homes = 0, threads = 0;
  nlohmann::json provenance = nlohmann::json::object();  ///< recorded in clusters.json
};

/// Clusters the set and writes OUT/clusters.json; returns its path. Prints the
/// summary on stdout unless quiet. Throws navbench::Error for bad options or
/// data (a test home among --scenes included).
std::string clusterDemos(const ClustersOptions& options);

/// One alpha of a calibration sweep: the set's clusters per 315 frames (the
/// paper's trajectory length) and their pose purity.
struct AlphaCandidate {
  double alpha = 0.0;
  double clusters_per_315 = 0.0;
  double purity = 0.0;
};

/// The calibrated alpha_c: among the candidates with purity >= 0.9, the one
/// whose cluster rate is nearest the paper's 23 per 315 frames (the first of
/// equals); when none is that pure, the purest (met = false). Throws
/// navbench::Error for no candidates.
size_t chooseAlpha(const std::vector<AlphaCandidate>& sweep, bool* met);

/// A set's clusters.json, read back.
struct ClustersFile {
  std::string demos_manifest_fnv1a64;          ///< the set it was made from
  bool share_per_home = false;                 ///< one set of centres per home
  std::vector<std::vector<int>> cluster_of;    ///< per trajectory, per decision: a cluster id (-1: none)
  /// The figures `train hlm` copies into its manifest (alpha, detector,
  /// max_features, frame_size, share_per_home, clusters_per_315_frames,
  /// purity, clusters, frames) and the clustering's wall seconds.
  nlohmann::json summary = nlohmann::json::object();
  double seconds = 0.0;
};

/// `path`, which must describe exactly the set of `demos_dir` (its manifest's
/// hash, every trajectory, every decision); else navbench::Error naming the
/// file and what differs.
ClustersFile readClustersFile(const std::string& path, const std::string& demos_dir, const demos::DemoFrames& data);

/// Per decision of `data`, a cluster id unique within the set, numbered by
/// first appearance: the file's ids are per trajectory, or per home when it
/// shared centres.
std::vector<int> globalClusterIds(const ClustersFile& clusters, const demos::DemoFrames& data);

struct MatchBenchOptions {
  std::string demos, scenes;
  int width = 320, height = 240, frames = 120, pairs = 200, max_features = 1024, cv_threads = 1, repeats = 3;
  double min_confidence = -1.0;  ///< < 0: the detector's calibrated alpha
  bool json = false;
};

/// describe_ms per frame and match_ms per pair of both detectors on the
/// set's first frames (neighbouring decisions, mostly true matches, and
/// random pairs of one trajectory, mostly not), best of `repeats`, printed
/// (JSON with json). Throws navbench::Error for bad options.
void benchHlmMatch(const MatchBenchOptions& options);

}  // namespace navbench::feudalnav
