#include "apps/GoalCalibration.h"

#include "agents/feudalnav/GoalThresholds.h"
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

double cosineDistance(const float* a, const float* b, int n) {
  double dot = 0.0;
  for (int i = 0; i < n; ++i) dot += static_cast<double>(a[i]) * b[i];
  return 1.0 - dot;  // features are unit vectors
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

  std::vector<feudalnav::GoalSample> samples;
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
      feudalnav::GoalSample smp;
      const auto& p = s.pose().position;
      const metrics::Point3 here{static_cast<double>(p.x()), static_cast<double>(p.y()), static_cast<double>(p.z())};
      smp.distance = metrics::euclideanDistance(here, goal_point);
      const std::vector<float> f = encode(*o);
      smp.latent = cosineDistance(f.data(), goal_features[e].data(), encoder->dimension());
      const feudalnav::Features cur = describe(o->rgb);
      smp.own = feudalnav::goalEvidence(matcher, cur, o->depth, goals[e], defaults);
      if (eps[other].scene_id != ep.scene_id || metrics::euclideanDistance(here, eps[other].goal.position) > 3.0)
        smp.foreign = feudalnav::goalEvidence(matcher, cur, o->depth, goals[other], defaults);
      samples.push_back(smp);
      const sim::Action a = follower.nextAction(s.pose(), goal_pose.position);
      if (a == sim::Action::Stop) break;
      o = &s.step(a);
    }
    std::fprintf(stderr, "\rgoal calibration: episode %zu/%zu, %zu frames", e + 1, eps.size(), samples.size());
  }
  std::fprintf(stderr, "\n");
  const feudalnav::GoalThresholds chosen = feudalnav::chooseGoalThresholds(samples);
  GoalCalibration out;
  out.config = chosen.config;
  nlohmann::ordered_json j = chosen.report;
  j["episodes"] = eps.size();
  j["homes"] = files.size();
  j["scenes"] = fs::absolute(r.scenes).string();
  j["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.json = j.dump(2) + "\n";
  demos::writeFileAtomic(r.out, out.json);
  return out;
}

}  // namespace navbench::app
