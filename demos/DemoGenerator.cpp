#include "demos/DemoGenerator.h"

#include "core/AtomicFile.h"

#include "core/Error.h"
#include "core/ParallelFor.h"
#include "core/SeededRng.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>

namespace navbench::demos {

namespace fs = std::filesystem;

DemoPreset demoPreset(const std::string& name) {
  if (name == "quick") return {"quick", 6, 3, 100};
  if (name == "paper") return {"paper", 117, 0, 0};
  fail("unknown demonstration preset '{}' (expected quick or paper)", name);
}

size_t beginSet(const std::vector<DemoScene>& all, int cap, const std::string& out, const char* what) {
  if (all.empty()) fail("demos: no scenes for {}", what);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) fail("demos: cannot create '{}': {}", out, ec.message());
  fs::remove(fs::path(out) / "manifest.json", ec);  // incomplete until rewritten
  return cap > 0 ? std::min<size_t>(all.size(), static_cast<size_t>(cap)) : all.size();
}

void finishSet(nlohmann::ordered_json m, const std::vector<DemoScene>& all, size_t scenes,
               const std::vector<std::string>& files, long long decisions, long long actions,
               const std::string& out) {
  nlohmann::ordered_json hashes = nlohmann::ordered_json::object();
  for (size_t i = 0; i < scenes; ++i) hashes[all[i].id] = all[i].hash;
  m["scenes"] = hashes;
  m["trajectories"] = files;
  m["decisions"] = decisions;
  m["actions"] = actions;
  writeFileAtomic((fs::path(out) / "manifest.json").string(), m.dump(2) + "\n");
}

DemoSummary generateDemos(const std::vector<DemoScene>& all, const DemoRequest& r) {
  const size_t n_scenes = beginSet(all, r.preset.scenes, r.out, "exploration");
  const auto t0 = std::chrono::steady_clock::now();
  ExpertConfig expert = r.expert;
  expert.max_decisions = r.preset.max_decisions;
  std::vector<Trajectory> done(static_cast<size_t>(r.preset.trajectories));
  parallelFor(done.size(), r.threads, [&](size_t k) {
    const DemoScene& s = all[k % n_scenes];
    sim::SimulatorConfig config;
    config.camera.width = r.width;
    config.camera.height = r.height;
    config.rgb = false;
    sim::Simulator sim(s.scene, s.collision, config);
    const uint64_t seed = mixSeed(r.seed ^ mixSeed(0x64656d6f73ull + k));
    std::mt19937_64 rng(seed);
    sim::Pose start;
    // Start where the expert can plan from: the planning space's largest
    // island (a pocket only the thin body fits in strands the expert).
    const nav::NavigableSpace& plan = s.planning->space();
    start.position = plan.sampleOnIsland(rng, plan.largestIsland());
    if (s.space->islandOf(start.position) < 0)
      start.position = s.space->snap(start.position, 0.5f).value_or(start.position);
    start.yaw = static_cast<float>(2.0 * M_PI * uniform01(rng));
    const ExpertRun run = runExpert(sim, *s.space, *s.planning, start, seed, expert, s.room_of);
    Trajectory& t = done[k];
    t.scene_id = s.id;
    t.scene_hash = s.hash;
    t.seed = seed;
    t.coverage = run.coverage;
    t.decisions = run.decisions;
    writeTrajectory((fs::path(r.out) / fmt::format("trajectory_{:04d}.json", k)).string(), t);
  });
  DemoSummary sum;
  sum.trajectories = static_cast<int>(done.size());
  nlohmann::ordered_json m;
  m["preset"] = r.preset.name;
  m["seed"] = r.seed;
  m["generator_version"] = 2;  // 2: first-leg clicks, 0.35 m planning clearance, starts where it can plan, one-way turns when cornered
  m["render_size"] = {r.width, r.height};
  m["click_size"] = {expert.click_camera.width, expert.click_camera.height};
  std::vector<std::string> files;
  for (size_t k = 0; k < done.size(); ++k) {
    files.push_back(fmt::format("trajectory_{:04d}.json", k));
    sum.decisions += static_cast<long long>(done[k].decisions.size());
    for (const Decision& d : done[k].decisions) sum.actions += d.actions.count;
  }
  finishSet(std::move(m), all, n_scenes, files, sum.decisions, sum.actions, r.out);
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sum;
}

namespace {

nlohmann::json readManifest(const std::string& dir) {
  const fs::path manifest = fs::path(dir) / "manifest.json";
  std::ifstream in(manifest);
  if (!in) fail("'{}' is not a complete demonstration set (no manifest.json)", dir);
  try {
    nlohmann::json m;
    in >> m;
    return m;
  } catch (const nlohmann::json::exception& e) {
    fail("'{}': malformed manifest: {}", manifest.string(), e.what());
  }
}

}  // namespace

std::vector<std::string> demoFiles(const std::string& dir) {
  const nlohmann::json m = readManifest(dir);
  try {
    std::vector<std::string> out;
    for (const auto& f : m.at("trajectories")) out.push_back((fs::path(dir) / f.get<std::string>()).string());
    return out;
  } catch (const nlohmann::json::exception& e) {
    fail("'{}': malformed manifest: field 'trajectories': {}", (fs::path(dir) / "manifest.json").string(), e.what());
  }
}

std::array<int, 2> demoClickSize(const std::string& dir) {
  const nlohmann::json m = readManifest(dir);
  if (!m.contains("click_size")) return {640, 480};
  try {
    const nlohmann::json& c = m.at("click_size");
    // Integers only: a float beyond int's range converts undefined.
    if (!c.is_array() || c.size() != 2 || !c[0].is_number_integer() || !c[1].is_number_integer() ||
        c[0].get<long long>() > 1 << 16 || c[1].get<long long>() > 1 << 16)
      fail("expected [width, height], two integers up to 65536, got {}", c.dump());
    const std::array<int, 2> size = {c[0].get<int>(), c[1].get<int>()};
    if (size[0] <= 0 || size[1] <= 0) fail("size {}x{} is not positive", size[0], size[1]);
    return size;
  } catch (const std::exception& e) {
    fail("'{}': malformed manifest: field 'click_size': {}", (fs::path(dir) / "manifest.json").string(), e.what());
  }
}

}  // namespace navbench::demos
