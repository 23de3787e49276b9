// FeudalNav's high-level manager clusters of a demonstration set
// (ClusterDemos.h): frames re-rendered from the poses, keypoint-matched,
// clustered (agents/feudalnav/KeypointClusters.h), scored against the
// simulator's poses, written to clusters.json; and the matcher's speed on
// a set's frames.
#include "agents/feudalnav/train/ClusterDemos.h"

#include "agents/feudalnav/KeypointClusters.h"

#include "core/AtomicFile.h"
#include "perception/KeypointMatcher.h"
#include "demos/TrainHomes.h"
#include "core/Error.h"
#include "core/PortablePath.h"
#include "core/FileHash.h"
#include "core/ParallelFor.h"
#include "core/SeededRng.h"
#include "demos/DemoGenerator.h"
#include "demos/FrameLoader.h"
#include "demos/Trajectory.h"
#include "sim/Renderer.h"

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <unordered_map>

namespace navbench::feudalnav {

namespace {

namespace fs = std::filesystem;
using perception::Features;

using perception::KeypointMatcher;

// The paper's figures (§3): 23 clusters per trajectory of 315 frames on
// average; and our purity target for a cluster's pairs.
constexpr double kTargetClustersPer315 = 23.0;
constexpr double kFramesPerTrajectory = 315.0;
constexpr double kMinPurity = 0.9;
constexpr double kPairMeters = 1.5;
constexpr double kPairDegrees = 45.0;
/// The calibrated thresholds at 320x240 (README, "clusters"), used without
/// --calibrate: ORB's 0.35 keeps purity >= 0.9 on both paper-set subsets
/// (0.30 misses it on one); SIFT's 0.75 on the one it was run on.
double defaultAlpha(perception::Detector d) { return d == perception::Detector::Orb ? 0.35 : 0.75; }

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

/// CPU time of the whole process (all threads), ms: on a shared machine
/// the figure that other users' load does not inflate.
double processCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

/// The 1-minute load average (-1 when unknown), printed beside timings.
double loadAverage() {
  double load = -1.0;
  if (FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf", &load) != 1) load = -1.0;
    std::fclose(f);
  }
  return load;
}

/// Frame k of a batch as an 8-bit RGB image (the loader hands floats in [0, 1]).
cv::Mat batchRgb(const ImageBatch& b, size_t k) {
  const size_t plane = static_cast<size_t>(b.width) * static_cast<size_t>(b.height);
  const float* src = b.rgbd.data() + k * 4 * plane;
  cv::Mat rgb(b.height, b.width, CV_8UC3);
  for (int y = 0; y < b.height; ++y) {
    cv::Vec3b* row = rgb.ptr<cv::Vec3b>(y);
    const size_t off = static_cast<size_t>(y) * static_cast<size_t>(b.width);
    for (int x = 0; x < b.width; ++x)
      for (int c = 0; c < 3; ++c)
        row[x][c] = static_cast<uchar>(std::lround(src[static_cast<size_t>(c) * plane + off + static_cast<size_t>(x)] * 255.0f));
  }
  return rgb;
}

/// The demonstration set, cut to the trajectories of its first `homes` homes
/// by scene id (0 = all), then to the first `limit` of those (0 = all),
/// with the homes they were made in.
struct LoadedSet {
  std::vector<std::string> files;
  size_t total = 0;  ///< trajectories in the whole set
  std::unique_ptr<demos::DemoFrames> frames;
  std::vector<size_t> offset;  ///< decision index of each trajectory's first decision
};

LoadedSet loadSet(const std::string& dir, const std::string& scenes_dir, int limit, int homes = 0) {
  if (limit < 0) fail("--limit-trajectories must be >= 0, got {}", limit);
  if (homes < 0) fail("--limit-homes must be >= 0, got {}", homes);
  LoadedSet s;
  const std::vector<std::string> all = demos::demoFiles(dir);
  s.total = all.size();
  std::vector<demos::Trajectory> read;
  std::set<std::string> ids;
  for (const std::string& f : all) {
    read.push_back(demos::readTrajectory(f));
    ids.insert(read.back().scene_id);
  }
  std::set<std::string> kept;  // the first `homes` scene ids
  for (const std::string& id : ids)
    if (homes == 0 || kept.size() < static_cast<size_t>(homes)) kept.insert(id);
  std::vector<demos::Trajectory> trajectories;
  for (size_t k = 0; k < all.size(); ++k) {
    if (limit > 0 && trajectories.size() >= static_cast<size_t>(limit)) break;
    if (!kept.count(read[k].scene_id)) continue;
    s.files.push_back(all[k]);
    trajectories.push_back(std::move(read[k]));
  }
  if (trajectories.empty()) fail("demonstration set '{}' has no trajectories", dir);
  std::map<std::string, demos::FrameScene> scenes = demos::loadFrameScenes(scenes_dir, trajectories);
  s.frames = std::make_unique<demos::DemoFrames>(std::move(trajectories), std::move(scenes));
  size_t at = 0;
  for (const demos::Trajectory& t : s.frames->trajectories()) {
    s.offset.push_back(at);
    at += t.decisions.size();
  }
  return s;
}

/// Trajectories clustered together: one each, or a home's (--share-per-home).
struct Group {
  std::vector<size_t> trajectories;  ///< in file order
  std::vector<size_t> frames;        ///< decision indices, trajectory after trajectory
};

std::vector<Group> makeGroups(const LoadedSet& s, bool per_home) {
  std::vector<Group> groups;
  std::map<std::string, size_t> of_home;
  const auto& ts = s.frames->trajectories();
  for (size_t t = 0; t < ts.size(); ++t) {
    size_t g = groups.size();
    if (per_home) {
      const auto [it, fresh] = of_home.emplace(ts[t].scene_id, groups.size());
      g = it->second;
      if (fresh) groups.emplace_back();
    } else {
      groups.emplace_back();
    }
    groups[g].trajectories.push_back(t);
    for (size_t d = 0; d < ts[t].decisions.size(); ++d) groups[g].frames.push_back(s.offset[t] + d);
  }
  return groups;
}

/// Renders the groups' frames in order (one render thread working ahead),
/// describes them on `threads` threads and hands each group's features, in
/// its frame order, to on_group. Adds the describing wall time to *describe_ms.
void describeGroups(const demos::DemoFrames& data, const std::vector<Group>& groups, int width, int height,
                    const KeypointMatcher& matcher, int threads, double* describe_ms,
                    const std::function<void(size_t, std::vector<Features>&)>& on_group) {
  constexpr size_t kBatch = 16;
  std::vector<std::vector<size_t>> batches;
  std::vector<std::pair<size_t, size_t>> where;  // batch -> (group, first frame in the group)
  for (size_t g = 0; g < groups.size(); ++g) {
    size_t first = 0;
    for (auto& b : splitBatches(groups[g].frames, kBatch)) {
      where.emplace_back(g, first);
      first += b.size();
      batches.push_back(std::move(b));
    }
  }
  sim::CameraSpec camera;
  camera.width = width;
  camera.height = height;
  sim::Renderer::planThreads(1, camera);
  demos::FramePrefetcher loader(data, batches, width, height, 1);
  ImageBatch batch;
  std::vector<Features> features;
  for (size_t b = 0; loader.next(batch); ++b) {
    const auto [g, first] = where[b];
    if (first == 0) features.assign(groups[g].frames.size(), Features{});
    const auto t0 = std::chrono::steady_clock::now();
    parallelFor(batch.count(), threads, [&](size_t k) { features[first + k] = matcher.describe(batchRgb(batch, k)); });
    *describe_ms += msSince(t0);
    if (first + batch.count() == groups[g].frames.size()) on_group(g, features);
  }
}

/// Confidences of one group's (frame, centre) pairs, each computed once and
/// kept for every alpha of a sweep; ids index the group's features.
class PairConfidences {
 public:
  /// Confidences below `min_confidence` (the sweep's lowest alpha) come
  /// back as 0 (KeypointMatcher::match), which changes no clustering decision.
  PairConfidences(const std::vector<Features>& features, const KeypointMatcher& matcher, double min_confidence,
                  int threads)
      : features_(features), matcher_(matcher), min_confidence_(min_confidence), threads_(threads) {}

  /// Matches `frame` against the centres it has not met yet, in parallel.
  void prepare(size_t frame, const std::vector<size_t>& centres) {
    std::vector<size_t> missing;
    for (size_t c : centres)
      if (!cache_.count(key(frame, c))) missing.push_back(c);
    if (missing.empty()) return;
    std::vector<float> conf(missing.size());
    const auto t0 = std::chrono::steady_clock::now();
    parallelFor(missing.size(), threads_, [&](size_t k) {
      conf[k] = static_cast<float>(matcher_.match(features_[frame], features_[missing[k]], min_confidence_).confidence);
    });
    match_ms_ += msSince(t0);
    matches_ += static_cast<long long>(missing.size());
    for (size_t k = 0; k < missing.size(); ++k) cache_[key(frame, missing[k])] = conf[k];
  }
  /// A prepared pair's confidence.
  double operator()(size_t frame, size_t centre) const { return cache_.at(key(frame, centre)); }

  long long matches() const { return matches_; }
  double matchMs() const { return match_ms_; }

 private:
  uint64_t key(size_t frame, size_t centre) const { return static_cast<uint64_t>(frame) * features_.size() + centre; }

  const std::vector<Features>& features_;
  const KeypointMatcher& matcher_;
  double min_confidence_;
  int threads_;
  std::unordered_map<uint64_t, float> cache_;
  long long matches_ = 0;
  double match_ms_ = 0.0;
};

/// One trajectory's clusters at one alpha.
struct TrajectoryClusters {
  std::vector<int> cluster_of;  ///< per decision; ids shared by the group's trajectories when clustered per home
  std::vector<int> centres;     ///< decisions of this trajectory that became centres, in id order
  int clusters = 0;             ///< distinct clusters its frames are in
};

/// The whole set at one alpha.
struct SweepPoint {
  double alpha = 0.0;
  long long clusters = 0, frames = 0;
  ClusterPurity purity;
  std::vector<TrajectoryClusters> trajectories;  ///< by trajectory index
  double clustersPer315() const { return frames ? kFramesPerTrajectory * static_cast<double>(clusters) / frames : 0.0; }
};

/// The clusters a pose oracle makes, to judge the matcher's against: a
/// frame joins the centre nearest by max(distance / meters, turn / radians)
/// when that is below 1 (within both), else becomes a centre.
class PoseConfidences {
 public:
  PoseConfidences(const demos::DemoFrames& data, const Group& group, double meters, double radians)
      : data_(data), group_(group), meters_(meters), radians_(radians) {}
  void prepare(size_t, const std::vector<size_t>&) {}
  double operator()(size_t frame, size_t centre) const {
    const sim::Pose& a = data_.decision(group_.frames[frame]).pose;
    const sim::Pose& b = data_.decision(group_.frames[centre]).pose;
    const double turn = std::abs(std::remainder(static_cast<double>(a.yaw) - b.yaw, 2.0 * M_PI));
    return std::max(0.0, 1.0 - std::max((a.position - b.position).norm() / meters_, turn / radians_));
  }

 private:
  const demos::DemoFrames& data_;
  const Group& group_;
  double meters_, radians_;
};

/// Clusters one group at point.alpha and adds it to `point`: one set of
/// centres for the whole group when `shared`, else one per trajectory.
/// `conf` is a PairConfidences or a PoseConfidences.
template <typename Confidences>
void clusterGroup(const demos::DemoFrames& data, const Group& group, bool shared, Confidences& conf,
                  SweepPoint& point) {
  const ClusterConfidence lookup = [&](size_t f, size_t c) { return conf(f, c); };
  std::unique_ptr<KeypointClusters> clusters;
  std::vector<int> cluster_of;  // of the frames clustered by `clusters`, with their poses
  std::vector<sim::Pose> poses;
  auto finish = [&] {
    if (!clusters) return;
    point.clusters += static_cast<long long>(clusters->centres().size());
    const ClusterPurity p =
        feudalnav::clusterPurity(cluster_of, poses, kPairMeters, kPairDegrees * M_PI / 180.0);
    point.purity.pairs += p.pairs;
    point.purity.close += p.close;
    point.purity.too_far += p.too_far;
    point.purity.turned += p.turned;
    cluster_of.clear();
    poses.clear();
  };
  size_t local = 0;  // the group's frame id of the trajectory's first decision
  for (size_t t : group.trajectories) {
    if (!clusters || !shared) {
      finish();
      clusters = std::make_unique<KeypointClusters>(point.alpha);
    }
    const demos::Trajectory& tr = data.trajectories()[t];
    TrajectoryClusters& out = point.trajectories[t];
    std::vector<char> seen;
    for (size_t d = 0; d < tr.decisions.size(); ++d) {
      const size_t f = local + d;
      conf.prepare(f, clusters->centres());
      const size_t before = clusters->centres().size();
      const int id = clusters->add(f, lookup);
      if (clusters->centres().size() > before) out.centres.push_back(static_cast<int>(d));
      out.cluster_of.push_back(id);
      if (static_cast<size_t>(id) >= seen.size()) seen.resize(static_cast<size_t>(id) + 1, 0);
      out.clusters += !seen[static_cast<size_t>(id)];
      seen[static_cast<size_t>(id)] = 1;
      cluster_of.push_back(id);
      poses.push_back(tr.decisions[d].pose);
    }
    point.frames += static_cast<long long>(tr.decisions.size());
    local += tr.decisions.size();
  }
  finish();
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

nlohmann::ordered_json sweepJson(const SweepPoint& p) {
  nlohmann::ordered_json j;
  j["alpha"] = p.alpha;
  j["clusters_per_315_frames"] = p.clustersPer315();
  j["purity"] = p.purity.purity();
  j["clusters"] = p.clusters;
  j["same_cluster_pairs"] = p.purity.pairs;
  j["pairs_too_far"] = p.purity.too_far;
  j["pairs_turned"] = p.purity.turned;
  return j;
}

}  // namespace

size_t chooseAlpha(const std::vector<AlphaCandidate>& sweep, bool* met) {
  if (sweep.empty()) fail("alpha calibration: no alphas to choose from");
  size_t best = sweep.size();
  for (size_t i = 0; i < sweep.size(); ++i) {
    if (sweep[i].purity < kMinPurity) continue;
    if (best == sweep.size() || std::abs(sweep[i].clusters_per_315 - kTargetClustersPer315) <
                                    std::abs(sweep[best].clusters_per_315 - kTargetClustersPer315))
      best = i;
  }
  *met = best < sweep.size();
  if (*met) return best;
  best = 0;
  for (size_t i = 1; i < sweep.size(); ++i)
    if (sweep[i].purity > sweep[best].purity) best = i;
  return best;
}

std::string clusterDemos(const ClustersOptions& o) {
  const auto t_start = std::chrono::steady_clock::now();
  if (o.calibrate && o.alpha >= 0.0) fail("--alpha and --calibrate exclude each other (the sweep is --alphas)");
  if (o.calibrate && o.alphas.empty()) fail("--alphas: empty grid");
  if (o.width <= 0 || o.height <= 0) fail("--width/--height: bad frame size {}x{}", o.width, o.height);
  perception::KeypointMatcherConfig mc;
  mc.detector = perception::detectorFromName(o.detector, "--detector");
  mc.max_features = o.max_features;
  const KeypointMatcher matcher(mc);
  std::vector<double> alphas = o.calibrate ? o.alphas : std::vector<double>{o.alpha >= 0.0 ? o.alpha : defaultAlpha(mc.detector)};
  for (double a : alphas)
    if (!(a >= 0.0 && a <= 1.0)) fail("{}: alpha {} is not in [0, 1]", o.calibrate ? "--alphas" : "--alpha", a);

  const LoadedSet set = loadSet(o.demos, o.scenes, o.limit, o.homes);
  const demos::DemoFrames& data = *set.frames;
  const std::vector<Group> groups = makeGroups(set, o.share);
  const int threads = o.threads > 0 ? o.threads : hardwareThreads();
  std::vector<SweepPoint> sweep(alphas.size());
  for (size_t a = 0; a < alphas.size(); ++a) {
    sweep[a].alpha = alphas[a];
    sweep[a].trajectories.resize(data.trajectories().size());
  }
  // Pose oracles at the purity tolerance (pairs then lie within twice it)
  // and at half of it (all pairs within it: purity 1).
  std::vector<SweepPoint> oracle(2);
  for (size_t k = 0; k < oracle.size(); ++k) {
    const double scale = k == 0 ? 0.5 : 1.0;
    oracle[k].alpha = 1e-9;  // any overlap of the radius joins
    oracle[k].trajectories.resize(data.trajectories().size());
    for (const Group& g : groups) {
      PoseConfidences pc(data, g, scale * kPairMeters, scale * kPairDegrees * M_PI / 180.0);
      clusterGroup(data, g, o.share, pc, oracle[k]);
    }
  }
  double describe_ms = 0.0, match_ms = 0.0;
  long long matches = 0;
  describeGroups(data, groups, o.width, o.height, matcher, threads, &describe_ms,
                 [&](size_t g, std::vector<Features>& features) {
                   PairConfidences conf(features, matcher, *std::min_element(alphas.begin(), alphas.end()), threads);
                   for (SweepPoint& p : sweep) clusterGroup(data, groups[g], o.share, conf, p);
                   matches += conf.matches();
                   match_ms += conf.matchMs();
                   std::fprintf(stderr, "\rnavbench: hlm clusters: %zu/%zu %s, %lld matches", g + 1, groups.size(),
                                o.share ? "homes" : "trajectories", matches);
                 });
  std::fprintf(stderr, "\n");

  bool met = true;
  std::vector<AlphaCandidate> candidates;
  for (const SweepPoint& q : sweep) candidates.push_back({q.alpha, q.clustersPer315(), q.purity.purity()});
  const size_t chosen = o.calibrate ? chooseAlpha(candidates, &met) : 0;
  const SweepPoint& p = sweep[chosen];
  std::vector<double> per_traj;
  nlohmann::ordered_json traj = nlohmann::ordered_json::array();
  for (size_t t = 0; t < data.trajectories().size(); ++t) {
    const demos::Trajectory& tr = data.trajectories()[t];
    const TrajectoryClusters& c = p.trajectories[t];
    if (!tr.decisions.empty()) per_traj.push_back(kFramesPerTrajectory * c.clusters / tr.decisions.size());
    traj.push_back({{"file", fs::path(set.files[t]).filename().string()},
                    {"scene_id", tr.scene_id},
                    {"frames", tr.decisions.size()},
                    {"clusters", c.clusters},
                    {"new_centres", c.centres.size()},
                    {"centres", c.centres},
                    {"cluster_of", c.cluster_of}});
  }
  double mean_per_traj = 0.0;
  for (double v : per_traj) mean_per_traj += v / static_cast<double>(per_traj.size());

  nlohmann::ordered_json j;
  j["alpha"] = p.alpha;
  j["detector"] = perception::detectorName(mc.detector);
  j["max_features"] = mc.max_features;
  j["frame_size"] = {o.width, o.height};
  j["share_per_home"] = o.share;
  j["clusters_per_315_frames"] = p.clustersPer315();
  j["purity"] = p.purity.purity();
  j["same_cluster_pairs"] = p.purity.pairs;
  j["pairs_too_far"] = p.purity.too_far;
  j["pairs_turned"] = p.purity.turned;
  j["pair_tolerance"] = {{"meters", kPairMeters}, {"degrees", kPairDegrees}};
  j["clusters"] = p.clusters;
  j["frames"] = p.frames;
  j["trajectory_clusters_per_315_frames"] = {{"mean", mean_per_traj}, {"median", median(per_traj)}};
  if (o.calibrate) {
    nlohmann::ordered_json s = nlohmann::ordered_json::array();
    for (const SweepPoint& q : sweep) s.push_back(sweepJson(q));
    j["calibration"] = {{"target_clusters_per_315_frames", kTargetClustersPer315},
                        {"min_purity", kMinPurity},
                        {"target_met", met},
                        {"sweep", s}};
  }
  nlohmann::ordered_json oj = nlohmann::ordered_json::array();
  for (size_t k = 0; k < oracle.size(); ++k) {
    nlohmann::ordered_json q = sweepJson(oracle[k]);
    q.erase("alpha");
    const double scale = k == 0 ? 0.5 : 1.0;
    oj.push_back(nlohmann::ordered_json{{"radius_meters", scale * kPairMeters}, {"radius_degrees", scale * kPairDegrees}});
    oj.back().update(q);
  }
  j["pose_oracle"] = oj;
  j["timing"] = {{"threads", threads},
                 {"describe_ms_per_frame", p.frames ? describe_ms / static_cast<double>(p.frames) : 0.0},
                 {"matches", matches},
                 {"match_ms_per_match", matches ? match_ms / static_cast<double>(matches) : 0.0},
                 {"wall_seconds", msSince(t_start) / 1000.0}};
  const fs::path manifest = fs::path(o.demos) / "manifest.json";
  j["demos"] = {{"dir", pathName(o.demos)},
                {"manifest_fnv1a64", fs::exists(manifest) ? fileFnv1aHex(manifest.string()) : std::string("none")},
                {"trajectories", data.trajectories().size()},
                {"of", set.total}};
  j["provenance"] = o.provenance;
  j["per_trajectory"] = traj;

  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec) fail("--out: cannot create '{}': {}", o.out, ec.message());
  const std::string path = (fs::path(o.out) / "clusters.json").string();
  writeFileAtomic(path, j.dump(1) + "\n");

  // stdout: everything but the per-frame lists.
  j.erase("per_trajectory");
  j.erase("provenance");
  j["clusters_json"] = path;
  if (o.quiet) return path;
  if (o.json) {
    std::printf("%s\n", j.dump().c_str());
    return path;
  }
  if (o.calibrate) {
    std::printf("%6s %12s %8s %9s %9s %8s %8s\n", "alpha", "clust/315fr", "purity", "clusters", "pairs", "too_far",
                "turned");
    for (const SweepPoint& q : sweep)
      std::printf("%6.3f %12.1f %8.3f %9lld %9lld %8lld %8lld%s\n", q.alpha, q.clustersPer315(), q.purity.purity(),
                  q.clusters, q.purity.pairs, q.purity.too_far, q.purity.turned, &q == &p ? "  <- chosen" : "");
    if (!met) std::printf("no alpha reaches purity %.2f: chose the purest\n", kMinPurity);
  }
  for (size_t k = 0; k < oracle.size(); ++k)
    std::printf("pose oracle, radius %.2f m / %.1f deg: %.1f clusters per 315 frames, purity %.3f\n",
                (k == 0 ? 0.5 : 1.0) * kPairMeters, (k == 0 ? 0.5 : 1.0) * kPairDegrees, oracle[k].clustersPer315(),
                oracle[k].purity.purity());
  std::printf("alpha %.3f (%s, %dx%d%s): %.1f clusters per 315 frames, purity %.3f over %lld pairs; "
              "%lld frames of %zu trajectories, %lld matches in %.0f s; wrote %s\n",
              p.alpha, perception::detectorName(mc.detector), o.width, o.height, o.share ? ", shared per home" : "",
              p.clustersPer315(), p.purity.purity(), static_cast<long long>(p.purity.pairs), p.frames,
              data.trajectories().size(), matches, msSince(t_start) / 1000.0, path.c_str());
  return path;
}

namespace {

/// How well confidence tells places apart: the pairs split by their poses
/// (within kPairMeters and kPairDegrees or not), each side's mean
/// confidence and share at or above `alpha`, and the ROC AUC (the
/// chance that a close pair has the higher confidence than a far one).
nlohmann::ordered_json byPose(const demos::DemoFrames& data, const std::vector<std::pair<size_t, size_t>>& pairs,
                              const std::vector<double>& conf, double alpha) {
  std::vector<double> close, far;
  for (size_t k = 0; k < pairs.size(); ++k) {
    const sim::Pose& a = data.decision(pairs[k].first).pose;
    const sim::Pose& b = data.decision(pairs[k].second).pose;
    const double turn = std::abs(std::remainder(static_cast<double>(a.yaw) - b.yaw, 2.0 * M_PI));
    const bool near = (a.position - b.position).norm() <= kPairMeters && turn <= kPairDegrees * M_PI / 180.0;
    (near ? close : far).push_back(conf[k]);
  }
  auto side = [alpha](const std::vector<double>& v) {
    double mean = 0.0, above = 0.0;
    for (double c : v) {
      mean += c;
      above += c >= alpha;
    }
    const double k = static_cast<double>(std::max<size_t>(v.size(), 1));
    return nlohmann::ordered_json{{"pairs", v.size()}, {"confidence_mean", mean / k}, {"at_alpha", above / k}};
  };
  double wins = 0.0;
  for (double c : close)
    for (double f : far) wins += c > f ? 1.0 : c == f ? 0.5 : 0.0;
  const double total = static_cast<double>(close.size()) * static_cast<double>(far.size());
  return {{"alpha", alpha}, {"close", side(close)}, {"far", side(far)}, {"auc", total > 0 ? wins / total : 0.0}};
}

struct Timing {
  double wall_ms = 0.0, cpu_ms = 0.0;
};

/// The fastest of `repeats` runs of fn, by wall and by CPU time separately:
/// other users' load only ever adds time.
template <typename Fn>
Timing bestOf(int repeats, Fn&& fn) {
  Timing best{1e300, 1e300};
  for (int r = 0; r < repeats; ++r) {
    const double cpu0 = processCpuMs();
    const auto t0 = std::chrono::steady_clock::now();
    fn();
    best.wall_ms = std::min(best.wall_ms, msSince(t0));
    best.cpu_ms = std::min(best.cpu_ms, processCpuMs() - cpu0);
  }
  return best;
}


/// Seconds-scale figures of both detectors on the same frames: describe_ms
/// per frame, match_ms per pair, over neighbouring decisions (mostly true
/// matches) and random pairs of one trajectory (mostly not, as in clustering).
}  // namespace

void benchHlmMatch(const MatchBenchOptions& o) {
  if (o.frames < 2 || o.pairs < 1 || o.repeats < 1)
    fail("--frames must be >= 2, --pairs and --repeats >= 1, got {}, {} and {}", o.frames, o.pairs, o.repeats);
  if (o.cv_threads >= 0) cv::setNumThreads(o.cv_threads);
  // Just the trajectories that hold the first `frames` decisions.
  LoadedSet probe;
  {
    size_t need = 0;
    int count = 0;
    for (const std::string& f : demos::demoFiles(o.demos)) {
      ++count;
      need += demos::readTrajectory(f).decisions.size();
      if (need >= static_cast<size_t>(o.frames)) break;
    }
    probe = loadSet(o.demos, o.scenes, count);
  }
  const demos::DemoFrames& data = *probe.frames;
  const size_t n = std::min(static_cast<size_t>(o.frames), data.size());
  std::vector<size_t> all(n);
  for (size_t i = 0; i < n; ++i) all[i] = i;
  std::vector<cv::Mat> rgb(n);
  {
    sim::CameraSpec camera;
    camera.width = o.width;
    camera.height = o.height;
    sim::Renderer::planThreads(1, camera);
    demos::FramePrefetcher loader(data, {all}, o.width, o.height, 1);
    ImageBatch batch;
    loader.next(batch);
    for (size_t k = 0; k < n; ++k) rgb[k] = batchRgb(batch, k);
  }
  // Pairs within one trajectory: neighbours, and random ones at least 10 decisions apart.
  std::vector<std::pair<size_t, size_t>> adjacent, random;
  for (size_t i = 0; i + 1 < n && adjacent.size() < static_cast<size_t>(o.pairs); ++i)
    if (&data.trajectoryOf(i) == &data.trajectoryOf(i + 1)) adjacent.emplace_back(i, i + 1);
  std::mt19937_64 rng(mixSeed(11));
  for (int tries = 0; random.size() < static_cast<size_t>(o.pairs) && tries < 100 * o.pairs; ++tries) {
    const size_t i = uniformIndex(rng, n), j = uniformIndex(rng, n);
    if (&data.trajectoryOf(i) == &data.trajectoryOf(j) && (i > j ? i - j : j - i) >= 10) random.emplace_back(i, j);
  }

  std::vector<std::pair<size_t, size_t>> pairs_all = adjacent;
  pairs_all.insert(pairs_all.end(), random.begin(), random.end());

  nlohmann::ordered_json j;
  j["frame_size"] = {o.width, o.height};
  j["frames"] = n;
  j["max_features"] = o.max_features;
  j["opencv_threads"] = cv::getNumThreads();
  j["load_average"] = loadAverage();
  j["repeats"] = o.repeats;
  for (perception::Detector det : {perception::Detector::Sift, perception::Detector::Orb}) {
    perception::KeypointMatcherConfig mc;
    mc.detector = det;
    mc.max_features = o.max_features;
    const KeypointMatcher matcher(mc);
    std::vector<Features> f(n);
    double keypoints = 0.0;
    const Timing describe = bestOf(o.repeats, [&] {
      keypoints = 0.0;
      for (size_t i = 0; i < n; ++i) {
        f[i] = matcher.describe(rgb[i]);
        keypoints += static_cast<double>(f[i].size());
      }
    });
    // Per pair; with min_confidence as clustering at alpha = min_confidence
    // calls it (geometry skipped where it cannot matter).
    std::vector<double> confidences;  // of the last pairs run
    auto run = [&](const std::vector<std::pair<size_t, size_t>>& pairs, double min_confidence) {
      double tentative = 0.0, inliers = 0.0, conf = 0.0;
      const Timing t = bestOf(o.repeats, [&] {
        tentative = inliers = conf = 0.0;
        confidences.clear();
        for (const auto& [a, b] : pairs) {
          const perception::MatchResult r = matcher.match(f[a], f[b], min_confidence);
          tentative += r.tentative;
          inliers += r.inliers;
          conf += r.confidence;
          confidences.push_back(r.confidence);
        }
      });
      const double k = static_cast<double>(std::max<size_t>(pairs.size(), 1));
      return nlohmann::ordered_json{{"pairs", pairs.size()},           {"match_ms", t.wall_ms / k},
                                    {"match_cpu_ms", t.cpu_ms / k},    {"tentative_mean", tentative / k},
                                    {"inliers_mean", inliers / k},     {"confidence_mean", conf / k}};
    };
    nlohmann::ordered_json d;
    d["describe_ms"] = describe.wall_ms / static_cast<double>(n);
    d["describe_cpu_ms"] = describe.cpu_ms / static_cast<double>(n);
    d["keypoints_mean"] = keypoints / static_cast<double>(n);
    const nlohmann::ordered_json adj = run(adjacent, 0.0);
    std::vector<double> all_conf = confidences;
    const nlohmann::ordered_json rnd = run(random, 0.0);
    all_conf.insert(all_conf.end(), confidences.begin(), confidences.end());
    const double na = static_cast<double>(adjacent.size()), nr = static_cast<double>(random.size());
    auto pooled = [&](const char* key) {
      return (adj[key].get<double>() * na + rnd[key].get<double>() * nr) / std::max(na + nr, 1.0);
    };
    d["match_ms"] = pooled("match_ms");
    d["match_cpu_ms"] = pooled("match_cpu_ms");
    d["adjacent"] = adj;
    d["random"] = rnd;
    const double alpha = o.min_confidence >= 0.0 ? o.min_confidence : defaultAlpha(det);
    d["alpha"] = alpha;
    d["random_min_confidence"] = run(random, alpha);
    d["by_pose"] = byPose(data, pairs_all, all_conf, alpha);
    j[perception::detectorName(det)] = d;
  }
  std::printf("%s\n", o.json ? j.dump().c_str() : j.dump(2).c_str());
}

ClustersFile readClustersFile(const std::string& path, const std::string& demos_dir, const demos::DemoFrames& data) {
  ClustersFile c;
  try {
    std::ifstream in(path);
    if (!in) fail("'{}' cannot be read", path);
    const nlohmann::json j = nlohmann::json::parse(in);
    const fs::path manifest = fs::path(demos_dir) / "manifest.json";
    const std::string hash = fs::exists(manifest) ? fileFnv1aHex(manifest.string()) : std::string("none");
    c.demos_manifest_fnv1a64 = j.at("demos").at("manifest_fnv1a64").get<std::string>();
    if (c.demos_manifest_fnv1a64 != hash)
      fail("'{}' was made from another demonstration set (manifest {} vs {}): remove it or pick another --out", path,
           c.demos_manifest_fnv1a64, hash);
    const auto& per = j.at("per_trajectory");
    if (per.size() != data.trajectories().size())
      fail("'{}' clusters {} trajectories, the set has {} (made with --limit-*?)", path, per.size(),
           data.trajectories().size());
    for (size_t t = 0; t < per.size(); ++t) {
      c.cluster_of.push_back(per[t].at("cluster_of").get<std::vector<int>>());
      if (c.cluster_of.back().size() != data.trajectories()[t].decisions.size())
        fail("'{}': trajectory {} has {} cluster ids for {} decisions", path, t, c.cluster_of.back().size(),
             data.trajectories()[t].decisions.size());
    }
    c.share_per_home = j.value("share_per_home", false);
    for (const char* key : {"alpha", "detector", "max_features", "frame_size", "share_per_home",
                            "clusters_per_315_frames", "purity", "clusters", "frames"})
      if (j.contains(key)) c.summary[key] = j[key];
    c.seconds = j.at("timing").value("wall_seconds", 0.0);
  } catch (const nlohmann::json::exception& e) {
    fail("'{}': malformed clusters file: {}", path, e.what());
  }
  return c;
}

std::vector<int> globalClusterIds(const ClustersFile& clusters, const demos::DemoFrames& data) {
  std::map<std::pair<std::string, int>, int> global;  // (trajectory or home, local id) -> id
  std::vector<int> out;
  out.reserve(data.size());
  for (size_t t = 0; t < clusters.cluster_of.size(); ++t) {
    const std::string group = clusters.share_per_home ? data.trajectories()[t].scene_id : std::to_string(t);
    for (int id : clusters.cluster_of[t])
      out.push_back(id < 0 ? -1 : global.emplace(std::make_pair(group, id), static_cast<int>(global.size())).first->second);
  }
  return out;
}

}  // namespace navbench::feudalnav
