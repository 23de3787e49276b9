#include "apps/GoalCalibration.h"

#include "agents/feudalnav/GoalMatch.h"
#include "agents/feudalnav/WayNetView.h"
#include "apps/TorchPlugin.h"
#include "core/Error.h"
#include "demos/Trajectory.h"
#include "episodes/EpisodeGenerator.h"
#include "eval/SceneCache.h"
#include "metrics/Spl.h"
#include "nav/ShortestPathFollower.h"
#include "sim/Simulator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

namespace navbench::app {

namespace {

namespace fs = std::filesystem;
using feudalnav::GoalEvidence;

/// One frame of a calibration walk.
struct Sample {
  double distance = 0.0;  ///< meters, feet to goal (the success criterion's)
  double latent = 0.0;    ///< cosine distance of the HLM features, frame to goal
  GoalEvidence own;       ///< against this episode's goal
  GoalEvidence foreign;   ///< against another episode's goal (never this place)
};

double cosineDistance(const float* a, const float* b, int n) {
  double dot = 0.0;
  for (int i = 0; i < n; ++i) dot += static_cast<double>(a[i]) * b[i];
  return 1.0 - dot;  // features are unit vectors
}

/// The evidence as stop and override inputs: confidence with its depth and area.
struct Point {
  double confidence, depth, area;
};

GoalCalibration choose(const std::vector<Sample>& samples) {
  feudalnav::GoalConfig g;
  std::vector<Point> near_stop, far_stop, unrelated;
  std::vector<double> near_latent;
  for (const Sample& s : samples) {
    (s.distance <= 1.0 ? near_stop : far_stop).push_back({s.own.confidence, s.own.median_depth, s.own.area_ratio});
    if (s.distance > 3.0) unrelated.push_back({s.own.confidence, s.own.median_depth, s.own.area_ratio});
    unrelated.push_back({s.foreign.confidence, s.foreign.median_depth, s.foreign.area_ratio});
    far_stop.push_back({s.foreign.confidence, s.foreign.median_depth, s.foreign.area_ratio});
    if (s.distance <= 2.0) near_latent.push_back(s.latent);
  }
  auto rate = [](const std::vector<Point>& v, auto&& fires) {
    if (v.empty()) return 0.0;
    double n = 0.0;
    for (const Point& p : v) n += fires(p) ? 1.0 : 0.0;
    return n / static_cast<double>(v.size());
  };
  // alpha_k: the lowest threshold (0.01 steps) with <= 2% unrelated overrides.
  g.alpha_k = 1.0;
  for (int a = 1; a <= 100; ++a) {
    const double alpha = a / 100.0;
    if (rate(unrelated, [&](const Point& p) { return p.confidence > 0 && p.confidence >= alpha; }) <= 0.02) {
      g.alpha_k = alpha;
      break;
    }
  }
  // alpha_m, psi: the most stops within 1 m with <= 0.5% false stops.
  double best_recall = -1.0;
  for (int a = 1; a <= 100; ++a)
    for (int q = 2; q <= 19; ++q) {
      feudalnav::GoalConfig c = g;
      c.alpha_m = a / 100.0;
      c.psi = q / 20.0;
      auto fires = [&](const Point& p) {
        return p.confidence > 0 && p.confidence >= c.alpha_m && (p.depth <= c.stop_depth_m || p.area >= c.psi);
      };
      if (rate(far_stop, fires) > 0.005) continue;
      const double recall = rate(near_stop, fires);
      if (recall > best_recall + 1e-12) {
        best_recall = recall;
        g.alpha_m = c.alpha_m;
        g.psi = c.psi;
      }
    }
  // The gate: 98% of frames within 2 m pass.
  if (!near_latent.empty()) {
    std::sort(near_latent.begin(), near_latent.end());
    g.gate = near_latent[std::min(near_latent.size() - 1, static_cast<size_t>(0.98 * near_latent.size()))];
  }
  GoalCalibration out;
  out.config = g;
  nlohmann::ordered_json j;
  j["thresholds"] = feudalnav::goalConfigJson(g);
  j["frames"] = samples.size();
  j["frames_within_1m"] = near_stop.size();
  j["stop_recall_within_1m"] = best_recall;
  const auto stops = [&](const Point& p) {
    return p.confidence > 0 && p.confidence >= g.alpha_m && (p.depth <= g.stop_depth_m || p.area >= g.psi);
  };
  j["false_stop_rate_beyond_1m"] = rate(far_stop, stops);
  j["unrelated_override_rate"] =
      rate(unrelated, [&](const Point& p) { return p.confidence > 0 && p.confidence >= g.alpha_k; });
  double passing = 0.0;
  for (const Sample& s : samples) passing += s.latent <= g.gate ? 1.0 : 0.0;
  j["gate_pass_rate_all_frames"] = samples.empty() ? 0.0 : passing / static_cast<double>(samples.size());
  // Stops by distance band, for the record.
  for (double lo : {0.0, 1.0, 1.5, 2.0, 3.0}) {
    const double hi = lo < 0.0 ? 1.0 : lo == 1.0 ? 1.5 : lo == 1.5 ? 2.0 : lo == 2.0 ? 3.0 : 1e9;
    std::vector<Point> band;
    for (const Sample& s : samples)
      if (s.distance > lo && s.distance <= hi) band.push_back({s.own.confidence, s.own.median_depth, s.own.area_ratio});
    j["stop_rate_by_distance"][fmt::format("{}-{}m", std::max(lo, 0.0), hi >= 1e9 ? std::string("inf") : fmt::format("{}", hi))] = {
        {"frames", band.size()}, {"stop_rate", rate(band, stops)}};
  }
  out.json = j.dump(2) + "\n";
  return out;
}

}  // namespace

GoalCalibration calibrateGoal(const GoalCalibrationRequest& r) {
  if (r.resume && fs::exists(r.out)) {
    std::ifstream in(r.out);
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
      fail("'{}': malformed JSON: {}", r.out, e.what());
    }
    return {feudalnav::goalConfigFromJson(j.at("thresholds")), j.dump(2) + "\n"};
  }
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<fs::path> files;
  if (!fs::is_directory(r.scenes)) fail("goal calibration: '{}' is not a directory of train homes", r.scenes);
  for (const auto& e : fs::directory_iterator(r.scenes))
    if (e.path().extension() == ".glb") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) fail("goal calibration: '{}' holds no .glb home", r.scenes);
  if (static_cast<int>(files.size()) > r.homes) files.resize(static_cast<size_t>(r.homes));

  eval::SceneCache cache(scenes::UpAxis::Y, sim::AgentShape{});
  std::vector<episodes::GeneratorScene> gen;
  for (const fs::path& f : files) {
    const auto res = cache.get(f.string());
    gen.push_back({f.filename().string(), res->scene, res->collision, res->geodesic});
  }
  episodes::GeneratorConfig config;
  const int per_split = std::max(1, (r.episodes + 5) / 6);
  config.quotas = {per_split, per_split, per_split, per_split, per_split, per_split};
  config.seed = r.seed + 101;
  config.threads = r.threads;
  std::fprintf(stderr, "goal calibration: %d episodes in %zu train homes ...\n", 6 * per_split, files.size());
  const std::vector<episodes::Episode> eps = episodes::EpisodeGenerator(config).generate(gen);
  if (eps.size() < 2) fail("goal calibration: the train homes in '{}' gave {} episodes", r.scenes, eps.size());

  std::unique_ptr<feudalnav::LatentEncoder> encoder = torchPlugin().loadLatentEncoder(r.hlm_dir, "smog", r.threads);
  const feudalnav::GoalConfig defaults;
  const feudalnav::KeypointMatcher matcher(feudalnav::goalMatcherConfig(defaults));
  const cv::Size match_size(defaults.match_width, defaults.match_height);
  demos::FrameBatch batch;
  batch.width = encoder->width();
  batch.height = encoder->height();
  batch.samples = {0};
  batch.rgbd.resize(static_cast<size_t>(4 * batch.width * batch.height));
  std::vector<float> feature;
  auto encode = [&](const sim::Observation& o) {
    feudalnav::frameFromImages(o.rgb, o.depth, batch.width, batch.height, batch.rgbd.data());
    encoder->encode(batch, feature);
    return feature;
  };
  auto describe = [&](const cv::Mat& rgb) {
    cv::Mat resized = rgb;
    if (rgb.size() != match_size) cv::resize(rgb, resized, match_size, 0, 0, cv::INTER_AREA);
    return matcher.describe(resized);
  };

  std::vector<Sample> samples;
  std::vector<feudalnav::Features> goals(eps.size());
  std::vector<std::vector<float>> goal_features(eps.size());
  std::map<std::string, std::unique_ptr<sim::Simulator>> sims;
  auto simOf = [&](const std::string& scene_id) -> sim::Simulator& {
    auto& s = sims[scene_id];
    if (!s) {
      const auto res = cache.get((fs::path(r.scenes) / scene_id).string());
      s = std::make_unique<sim::Simulator>(res->scene, res->collision, sim::SimulatorConfig{});
    }
    return *s;
  };
  for (size_t e = 0; e < eps.size(); ++e) {
    sim::Simulator& s = simOf(eps[e].scene_id);
    const sim::Observation g = s.renderAt(eps[e].goal.toPose());
    goals[e] = describe(g.rgb);
    goal_features[e] = encode(g);
  }
  for (size_t e = 0; e < eps.size(); ++e) {
    const episodes::Episode& ep = eps[e];
    const size_t other = (e + eps.size() / 2) % eps.size();  // another episode's goal: a negative
    sim::Simulator& s = simOf(ep.scene_id);
    const auto res = cache.get((fs::path(r.scenes) / ep.scene_id).string());
    nav::ShortestPathFollower follower(*res->geodesic);
    const sim::Pose goal_pose = ep.goal.toPose();
    const metrics::Point3 goal_point = ep.goal.position;
    const sim::Observation* o = &s.reset(ep.start.toPose());
    for (int step = 0; step < 300; ++step) {
      Sample smp;
      const auto& p = s.pose().position;
      smp.distance = metrics::euclideanDistance({static_cast<double>(p.x()), static_cast<double>(p.y()), static_cast<double>(p.z())}, goal_point);
      const std::vector<float> f = encode(*o);
      smp.latent = cosineDistance(f.data(), goal_features[e].data(), encoder->dimension());
      const feudalnav::Features cur = describe(o->rgb);
      smp.own = feudalnav::goalEvidence(matcher, cur, o->depth, goals[e], defaults);
      smp.foreign = feudalnav::goalEvidence(matcher, cur, o->depth, goals[other], defaults);
      samples.push_back(smp);
      const sim::Action a = follower.nextAction(s.pose(), goal_pose.position);
      if (a == sim::Action::Stop) break;
      o = &s.step(a);
    }
    std::fprintf(stderr, "\rgoal calibration: episode %zu/%zu, %zu frames", e + 1, eps.size(), samples.size());
  }
  std::fprintf(stderr, "\n");
  GoalCalibration out = choose(samples);
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(out.json);
  j["episodes"] = eps.size();
  j["homes"] = files.size();
  j["scenes"] = fs::absolute(r.scenes).string();
  j["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.json = j.dump(2) + "\n";
  demos::writeFileAtomic(r.out, out.json);
  return out;
}

}  // namespace navbench::app
