#include "agents/feudalnav/train/GoalCalibration.h"

#include "core/AtomicFile.h"

#include "agents/feudalnav/GoalThresholds.h"
#include "agents/feudalnav/WayNetView.h"
#include "learn/LatentEncoder.h"
#include "core/Error.h"
#include "core/Json.h"
#include "core/Protocol.h"
#include "episodes/TrajectoryRecord.h"
#include "demos/TrainHomes.h"
#include "demos/Trajectory.h"
#include "episodes/EpisodeGenerator.h"
#include "nav/Geodesic.h"
#include "nav/NavigableSpace.h"
#include "scenes/MeshLoader.h"
#include "sim/CollisionWorld.h"
#include "metrics/Spl.h"
#include "nav/ShortestPathFollower.h"
#include "sim/Simulator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

namespace navbench::feudalnav {

namespace {

namespace fs = std::filesystem;


/// A train home ready to walk: mesh, collision and geodesic (its navigable
/// map cached beside the file, as the evaluator's scene cache does).
struct WalkableHome {
  std::shared_ptr<const sim::Scene> scene;
  std::shared_ptr<const sim::CollisionWorld> collision;
  std::shared_ptr<const nav::Geodesic> geodesic;
};

class Homes {
 public:
  const WalkableHome& get(const std::string& path) {
    WalkableHome& h = homes_[path];
    if (!h.scene) {
      h.scene = std::make_shared<const sim::Scene>(scenes::loadScene(path, scenes::UpAxis::Y));
      h.collision = std::make_shared<const sim::CollisionWorld>(*h.scene, sim::AgentShape{});
      nav::NavigableConfig nav;
      h.geodesic = std::make_shared<const nav::Geodesic>(
          nav::NavigableSpace::loadOrBuild(*h.scene, path + ".navmap", nav));
    }
    return h;
  }

 private:
  std::map<std::string, WalkableHome> homes_;
};

metrics::Point3 point3(const Eigen::Vector3f& p) {
  return {static_cast<double>(p.x()), static_cast<double>(p.y()), static_cast<double>(p.z())};
}

double cosineDistance(const float* a, const float* b, int n) {
  double dot = 0.0;
  for (int i = 0; i < n; ++i) dot += static_cast<double>(a[i]) * b[i];
  return 1.0 - dot;  // features are unit vectors
}

/// One walk to sample. A generated episode is walked along the shortest
/// path from its start; a recorded trajectory's poses are visited in order.
struct Walk {
  std::string scene_id;
  sim::Pose start, goal;          ///< start: a generated episode's only
  std::vector<sim::Pose> poses;  ///< empty: the shortest path from start
};

std::vector<Walk> generatedWalks(const GoalSampleRequest& r, const std::vector<fs::path>& files, Homes& cache) {
  std::vector<episodes::GeneratorScene> gen;
  for (const fs::path& f : files) {
    const WalkableHome* res = &cache.get(f.string());
    gen.push_back({f.filename().string(), res->scene, res->collision, res->geodesic});
  }
  episodes::GeneratorConfig config;
  const int per_split = std::max(1, (r.episodes + 5) / 6);
  config.quotas = {per_split, per_split, per_split, per_split, per_split, per_split};
  config.seed = r.generator_seed;
  config.threads = r.threads;
  std::fprintf(stderr, "%s: %d episodes in %zu train homes ...\n", r.who.c_str(), 6 * per_split, files.size());
  std::vector<Walk> walks;
  for (const episodes::Episode& e : episodes::EpisodeGenerator(config).generate(gen))
    walks.push_back({e.scene_id, e.start.toPose(), e.goal.toPose(), {}});
  return walks;
}

/// The trajectories `eval --trajectories` wrote under `dir` (sorted by
/// path), every `every`-th pose; each must be of one of `homes`.
std::vector<Walk> recordedWalks(const std::string& dir, int every, const std::vector<fs::path>& homes,
                                const std::string& who) {
  if (!fs::is_directory(dir)) fail("{}: trajectories '{}' is not a directory (`eval --trajectories` writes one)", who, dir);
  if (every < 1) fail("{}: a pose stride of {} (want >= 1)", who, every);
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) fail("{}: no trajectory .json under '{}'", who, dir);
  std::vector<Walk> walks;
  for (const fs::path& f : files) {
    episodes::RecordedTrajectory t = episodes::readTrajectoryJson(f.string());
    if (std::none_of(homes.begin(), homes.end(), [&](const fs::path& h) { return h.filename() == t.scene_id; }))
      fail("'{}': field 'scene_id' = '{}' is not one of the train homes given (a trajectory of a test home is refused)",
           f.string(), t.scene_id);
    Walk w{t.scene_id, {}, t.goal, {}};
    for (size_t k = 0; k < t.poses.size(); k += static_cast<size_t>(every)) w.poses.push_back(t.poses[k]);
    walks.push_back(std::move(w));
  }
  std::fprintf(stderr, "%s: %zu recorded trajectories from '%s' ...\n", who.c_str(), walks.size(), dir.c_str());
  return walks;
}

}  // namespace

GoalSampleSet collectGoalSamples(const GoalSampleRequest& r) {
  // Train homes only: a test home is refused by its mesh hash.
  std::vector<fs::path> files;
  for (const std::string& f : demos::trainHomeFiles(r.scenes, r.homes, r.who)) files.push_back(f);

  Homes cache;
  const std::vector<Walk> eps =
      r.trajectories.empty() ? generatedWalks(r, files, cache) : recordedWalks(r.trajectories, r.every, files, r.who);
  if (eps.size() < 2) fail("{}: the train homes in '{}' gave {} walks", r.who, r.scenes, eps.size());
  std::unique_ptr<learn::LatentEncoder> encoder = learn::loadLatentEncoder(r.hlm_dir, "smog", r.threads);
  const perception::KeypointMatcher matcher(goalMatcherConfig(r.match));
  const cv::Size match_size(r.match.match_width, r.match.match_height);
  ImageBatch batch;
  batch.width = encoder->width();
  batch.height = encoder->height();
  batch.samples = {0};
  batch.rgbd.resize(static_cast<size_t>(4 * batch.width * batch.height));
  std::vector<float> feature;
  auto encode = [&](const sim::Observation& o) {
    frameFromImages(o.rgb, o.depth, batch.width, batch.height, batch.rgbd.data());
    encoder->encode(batch, feature);
    return feature;
  };
  auto describe = [&](const cv::Mat& rgb) {
    cv::Mat resized = rgb;
    if (rgb.size() != match_size) cv::resize(rgb, resized, match_size, 0, 0, cv::INTER_AREA);
    return matcher.describe(resized);
  };

  GoalSampleSet out;
  out.episodes = eps.size();
  out.homes = files.size();
  std::vector<perception::Features> goals(eps.size());
  std::vector<std::vector<float>> goal_features(eps.size());
  std::vector<cv::Mat> goal_depths(eps.size());  // goal_pose only
  std::map<std::string, std::unique_ptr<sim::Simulator>> sims;
  auto simOf = [&](const std::string& scene_id) -> sim::Simulator& {
    auto& s = sims[scene_id];
    if (!s) {
      const WalkableHome* res = &cache.get((fs::path(r.scenes) / scene_id).string());
      s = std::make_unique<sim::Simulator>(res->scene, res->collision, sim::SimulatorConfig{});
    }
    return *s;
  };
  for (size_t e = 0; e < eps.size(); ++e) {
    sim::Simulator& s = simOf(eps[e].scene_id);
    const sim::Observation g = s.renderAt(eps[e].goal);
    goals[e] = describe(g.rgb);
    goal_features[e] = encode(g);
    if (r.goal_pose) goal_depths[e] = g.depth.clone();
  }
  // The next episode (cyclically) made in another home, for cross-home negatives; -1: one home only.
  std::vector<long> elsewhere(eps.size(), -1);
  for (size_t e = 0; e < eps.size(); ++e)
    for (size_t k = 1; k < eps.size(); ++k)
      if (eps[(e + k) % eps.size()].scene_id != eps[e].scene_id) {
        elsewhere[e] = static_cast<long>((e + k) % eps.size());
        break;
      }
  double check_seconds = 0.0;
  for (size_t e = 0; e < eps.size(); ++e) {
    const Walk& ep = eps[e];
    const size_t other = (e + eps.size() / 2) % eps.size();  // another walk's goal: a negative
    sim::Simulator& s = simOf(ep.scene_id);
    const metrics::Point3 goal_point = point3(ep.goal.position);
    auto sample = [&](const sim::Pose& pose, const sim::Observation& o) {
      GoalSample smp;
      smp.episode = e;
      const metrics::Point3 here = point3(pose.position);
      smp.distance = metrics::euclideanDistance(here, goal_point);
      smp.heading_deg = std::abs(std::remainder(static_cast<double>(pose.yaw) - ep.goal.yaw, 2.0 * M_PI)) * 180.0 / M_PI;
      const std::vector<float> f = encode(o);
      smp.latent = cosineDistance(f.data(), goal_features[e].data(), encoder->dimension());
      const auto c0 = std::chrono::steady_clock::now();
      const perception::Features cur = describe(o.rgb);
      smp.own = goalEvidence(matcher, cur, o.depth, goals[e], r.match);
      if (r.goal_pose && smp.own.inliers > 0)
        smp.pose_distance = goalPoseDistance(matcher, cur, o.depth, goals[e], goal_depths[e], r.match, kProtocol.hfov_deg);
      check_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
      smp.foreign_same_home = eps[other].scene_id == ep.scene_id;
      if (!smp.foreign_same_home || metrics::euclideanDistance(here, point3(eps[other].goal.position)) > 3.0)
        smp.foreign = goalEvidence(matcher, cur, o.depth, goals[other], r.match);
      if (r.other_home_negatives && elsewhere[e] >= 0)
        smp.other_home = goalEvidence(matcher, cur, o.depth, goals[static_cast<size_t>(elsewhere[e])], r.match);
      out.samples.push_back(smp);
    };
    if (ep.poses.empty()) {
      const WalkableHome* res = &cache.get((fs::path(r.scenes) / ep.scene_id).string());
      nav::ShortestPathFollower follower(*res->geodesic);
      const sim::Observation* o = &s.reset(ep.start);
      for (int step = 0; step < 300; ++step) {
        sample(s.pose(), *o);
        const sim::Action a = follower.nextAction(s.pose(), ep.goal.position);
        if (a == sim::Action::Stop) break;
        o = &s.step(a);
      }
    } else {
      for (const sim::Pose& pose : ep.poses) sample(pose, s.renderAt(pose));
    }
    std::fprintf(stderr, "\r%s: walk %zu/%zu, %zu frames", r.who.c_str(), e + 1, eps.size(), out.samples.size());
  }
  std::fprintf(stderr, "\n");
  out.check_ms = out.samples.empty() ? 0.0 : 1000.0 * check_seconds / static_cast<double>(out.samples.size());
  return out;
}

GoalCalibration calibrateGoal(const GoalCalibrationRequest& r) {
  if (r.resume && fs::exists(r.out)) {
    const JsonDoc doc = readJsonFile(r.out);
    const JsonField thresholds = doc.root().at("thresholds");
    try {
      return {goalConfigFromJson(thresholds.raw()), doc.json().dump(2) + "\n"};
    } catch (const Error& e) {
      thresholds.fail(std::string("is malformed: ") + e.what());
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  GoalSampleRequest q;
  q.scenes = r.scenes;
  q.hlm_dir = r.hlm_dir;
  q.episodes = r.episodes;
  q.homes = r.homes;
  q.generator_seed = r.seed + 101;
  q.threads = r.threads;
  q.match = r.match;
  const GoalSampleSet set = collectGoalSamples(q);
  const GoalThresholds chosen = chooseGoalThresholds(set.samples, r.match);
  GoalCalibration out;
  out.config = chosen.config;
  nlohmann::ordered_json j = chosen.report;
  j["episodes"] = set.episodes;
  j["homes"] = set.homes;
  j["scenes"] = fs::path(r.scenes).filename().string();  // by name: no machine path in the model
  j["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.json = j.dump(2) + "\n";
  writeFileAtomic(r.out, out.json);
  return out;
}

}  // namespace navbench::feudalnav
