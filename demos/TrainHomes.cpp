#include "demos/TrainHomes.h"

#include "core/Error.h"
#include "core/FileHash.h"
#include "core/Hash.h"
#include "scenes/HomeGenerator.h"
#include "scenes/MeshExporter.h"
#include "scenes/MeshLoader.h"
#include "scenes/SceneSet.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <set>
#include <utility>

namespace navbench::demos {

namespace fs = std::filesystem;

namespace {

/// File hashes of the test homes as generated (made once per process).
const std::set<std::string>& testHomeHashes() {
  static const std::set<std::string> hashes = [] {
    std::set<std::string> out;
    for (const scenes::SceneSetEntry& e : scenes::sceneSet("test")) {
      const std::vector<uint8_t> glb = scenes::encodeGlb(scenes::generateHome(e.seed, e.name).scene);
      out.insert(
          fmt::format("{:016x}", fnv1a(std::string_view(reinterpret_cast<const char*>(glb.data()), glb.size()))));
    }
    return out;
  }();
  return hashes;
}

}  // namespace

void refuseTestHome(const std::string& file, const std::string& hash, const std::string& use) {
  if (testHomeHashes().count(hash))
    fail("'{}' is a home of the test set (same mesh as one): {} use train homes only", file, use);
}

namespace {

/// trainHomeFiles' files with their FNV-1a 64 hashes (each file hashed once).
std::vector<std::pair<std::string, std::string>> hashedTrainHomes(const std::string& dir, int count,
                                                                  const std::string& use) {
  if (!fs::is_directory(dir)) fail("--scenes '{}' is not a directory", dir);
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".glb") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  if (files.empty()) fail("--scenes '{}' holds no .glb homes", dir);
  if (count > 0 && static_cast<int>(files.size()) > count) files.resize(static_cast<size_t>(count));
  std::vector<std::pair<std::string, std::string>> out;
  for (const std::string& f : files) {
    out.emplace_back(f, fileFnv1aHex(f));
    refuseTestHome(f, out.back().second, use);
  }
  return out;
}

}  // namespace

std::vector<std::string> trainHomeFiles(const std::string& dir, int count, const std::string& use) {
  std::vector<std::string> files;
  for (const auto& [f, hash] : hashedTrainHomes(dir, count, use)) files.push_back(f);
  return files;
}

std::vector<DemoScene> loadTrainHomes(const std::string& dir, int count) {
  std::vector<DemoScene> scenes;
  for (const auto& [f, hash] : hashedTrainHomes(dir, count, "demonstrations")) {
    DemoScene s;
    s.id = fs::path(f).filename().string();
    s.hash = hash;
    std::fprintf(stderr, "navbench: demos: preparing %s\n", s.id.c_str());
    s.scene = std::make_shared<const sim::Scene>(scenes::loadScene(f));
    s.collision = std::make_shared<const sim::CollisionWorld>(*s.scene);
    s.space = nav::NavigableSpace::build(*s.scene);
    nav::NavigableConfig fat;
    fat.agent.radius = ExpertConfig().planning_radius;
    s.planning = std::make_shared<const nav::Geodesic>(nav::NavigableSpace::build(*s.scene, fat));
    const fs::path sidecar = fs::path(f).replace_extension(".json");
    if (fs::exists(sidecar)) {
      const scenes::Sidecar side = scenes::readSidecar(sidecar.string());
      s.room_of = [rooms = side.rooms](const Eigen::Vector3f& p) {
        for (const auto& r : rooms)
          if (r.footprint.contains(p.x(), p.z())) return r.kind;
        return std::string();
      };
    }
    scenes.push_back(std::move(s));
  }
  return scenes;
}

std::map<std::string, FrameScene> loadFrameScenes(const std::string& dir, const std::vector<Trajectory>& trajectories) {
  if (!fs::is_directory(dir)) fail("--scenes '{}' is not a directory", dir);
  std::map<std::string, FrameScene> out;
  for (const Trajectory& t : trajectories) {
    if (out.count(t.scene_id)) continue;
    const fs::path f = fs::path(dir) / t.scene_id;
    if (!fs::exists(f)) fail("--scenes '{}' has no '{}', which the demonstrations were made in", dir, t.scene_id);
    const std::string hash = fileFnv1aHex(f.string());
    refuseTestHome(f.string(), hash, "training and calibration");
    out[t.scene_id] = {hash, std::make_shared<const sim::Scene>(scenes::loadScene(f.string()))};
  }
  return out;
}

DemoFrames trainingFrames(std::vector<Trajectory> trajectories, const std::string& dir) {
  std::map<std::string, FrameScene> scenes = loadFrameScenes(dir, trajectories);  // before the move
  return DemoFrames(std::move(trajectories), std::move(scenes));
}

}  // namespace navbench::demos
