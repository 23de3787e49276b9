#include "demos/LavnExport.h"

#include "core/AtomicFile.h"

#include "core/Error.h"
#include "core/ParallelFor.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>

namespace navbench::demos {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

void writeImage(const fs::path& path, const cv::Mat& image, const std::vector<int>& params = {}) {
  bool ok = false;
  try {
    ok = cv::imwrite(path.string(), image, params);
  } catch (const cv::Exception& e) {
    fail("cannot write image '{}': {}", path.string(), e.what());
  }
  if (!ok) fail("cannot write image '{}'", path.string());
}

json vec3(const Eigen::Vector3f& p) { return json::array({p.x(), p.y(), p.z()}); }

json actionNames(const Decision& d) {
  json out = json::array();
  for (int i = 0; i < d.actions.count; ++i) out.push_back(sim::actionName(d.actions[i]));
  return out;
}

/// Writes one trajectory's folder under `tmp` (created empty).
void writeFolder(const fs::path& tmp, const Trajectory& t, sim::Simulator& sim) {
  const std::string env = fs::path(t.scene_id).stem().string();
  const size_t n = t.decisions.size();
  json graph, steps = json::array(), actions = json::array();
  cv::Mat bgr, depth_mm;
  for (size_t i = 0; i < n; ++i) {
    const Decision& d = t.decisions[i];
    const sim::Observation& obs = sim.reset(d.pose);
    const std::string rgb_name = fmt::format("rgb_{:05d}.jpg", i), depth_name = fmt::format("depth_{:05d}.png", i);
    cv::cvtColor(obs.rgb, bgr, cv::COLOR_RGB2BGR);
    writeImage(tmp / rgb_name, bgr, {cv::IMWRITE_JPEG_QUALITY, 95});
    obs.depth.convertTo(depth_mm, CV_16UC1, 1000.0);  // rounds and saturates
    // An explicit level also leaves OpenCV's default RLE strategy, which makes
    // smooth 16-bit depth ~20x larger (150 KB instead of 8 KB a frame).
    writeImage(tmp / depth_name, depth_mm, {cv::IMWRITE_PNG_COMPRESSION, 1});
    double heading = std::fmod(static_cast<double>(sim::radToDeg(d.pose.yaw)), 360.0);
    if (heading < 0.0) heading += 360.0;
    graph[fmt::format("node{}", i)] = {{"img_path", rgb_name},
                                       {"depth_path", depth_name},
                                       {"location", vec3(d.pose.position)},
                                       {"orientation", heading},
                                       {"click_point", {d.click.u, d.click.v}},
                                       {"reason", "explore"}};
    json collided = json::array();
    for (int k = 0; k < d.actions.count; ++k) collided.push_back(d.collided[static_cast<size_t>(k)]);
    steps.push_back({{"rgb", rgb_name},
                     {"depth", depth_name},
                     {"position", vec3(d.pose.position)},
                     {"yaw_deg", sim::radToDeg(sim::wrapAngle(d.pose.yaw))},
                     {"click", {d.click.u, d.click.v}},
                     {"actions", actionNames(d)},
                     {"collided", collided}});
    actions.push_back(actionNames(d));
  }
  json edges = json::array();
  for (size_t i = 0; i < n; ++i) {
    json row = json::array();
    for (size_t j = 0; j < n; ++j) row.push_back(i + 1 == j || j + 1 == i ? 1 : 0);
    edges.push_back(std::move(row));
  }
  graph["edges"] = std::move(edges);
  graph["goal_location"] = nullptr;
  graph["start_location"] = n ? vec3(t.decisions[0].pose.position) : json(nullptr);
  graph["landmarks"] = json::array();
  graph["actions"] = std::move(actions);
  graph["env_name"] = env;
  writeFileAtomic((tmp / "worker_graph.json").string(), graph.dump() + "\n");
  json traj = {{"scene_id", t.scene_id}, {"steps", std::move(steps)}};
  writeFileAtomic((tmp / "trajectory.json").string(), traj.dump() + "\n");
}

}  // namespace

std::string lavnFolderName(const std::string& scene_id, size_t k) {
  return fmt::format("traj_{}_{}", fs::path(scene_id).stem().string(), k);
}

LavnExportSummary exportLavn(const std::string& dir, const std::vector<DemoScene>& scenes, int threads) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<std::string> files = demoFiles(dir);
  std::map<std::string, const DemoScene*> by_id;
  for (const DemoScene& s : scenes) by_id[s.id] = &s;
  std::vector<long long> frames(files.size(), 0);
  parallelFor(files.size(), threads, [&](size_t k) {
    const Trajectory t = readTrajectory(files[k]);
    const auto it = by_id.find(t.scene_id);
    if (it == by_id.end()) fail("export: '{}' was made in '{}', which is not among the scenes given", files[k], t.scene_id);
    const DemoScene& s = *it->second;
    if (s.hash != t.scene_hash)
      fail("export: '{}' was made in '{}' with hash {}, the scene given has hash {}", files[k], t.scene_id,
           t.scene_hash, s.hash);
    const fs::path final_dir = fs::path(dir) / lavnFolderName(t.scene_id, k);
    const fs::path tmp = fs::path(dir) / ("." + lavnFolderName(t.scene_id, k) + ".tmp");
    std::error_code ec;
    fs::remove_all(tmp, ec);
    fs::create_directories(tmp, ec);
    if (ec) fail("export: cannot create '{}': {}", tmp.string(), ec.message());
    sim::SimulatorConfig config;  // RGB-D at the click camera's size, where the clicks are
    config.camera = ExpertConfig().click_camera;
    sim::Simulator sim(s.scene, s.collision, config);
    writeFolder(tmp, t, sim);
    fs::remove_all(final_dir, ec);
    if (ec) fail("export: cannot replace '{}': {}", final_dir.string(), ec.message());
    fs::rename(tmp, final_dir, ec);
    if (ec) fail("export: cannot rename '{}' to '{}': {}", tmp.string(), final_dir.string(), ec.message());
    frames[k] = static_cast<long long>(t.decisions.size());
  });
  LavnExportSummary sum;
  sum.trajectories = static_cast<int>(files.size());
  for (long long f : frames) sum.frames += f;
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sum;
}

}  // namespace navbench::demos
