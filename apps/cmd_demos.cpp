// `navbench demos generate --scenes DIR [--kind exploration|shortest-path]
//  --preset quick|cpu|paper [--seed S] [--threads K] [--export-images]
//  --out DIR`: point-click exploration demonstrations in train homes
// (demos/), optionally with LAVN-layout image folders, or shortest-path
// walks of image-goal episodes made there (ShortestPathDemos.h). `navbench demos stats DIR [--json] [--heatmap PNG]`: what a set
// holds and where its clicks fall. `navbench demos show DIR --trajectory N
// --scenes SDIR --out SHEET.png [--every K]`: a contact sheet (demos/DemoSheet.h).
#include "apps/Commands.h"

#include "core/AtomicFile.h"
#include "demos/TrainHomes.h"
#include "core/Error.h"
#include "core/SeededRng.h"
#include "core/ThreadBudget.h"
#include "demos/ClickHeatmap.h"
#include "demos/DemoGenerator.h"
#include "demos/DemoSheet.h"
#include "demos/FrameLoader.h"
#include "demos/LavnExport.h"
#include "demos/ShortestPathDemos.h"
#include "demos/Trajectory.h"
#include "sim/Renderer.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <random>

namespace navbench::app {

namespace {

namespace fs = std::filesystem;

/// PNG through a temporary file and a rename: a heat map that exists is whole.
void writePngAtomic(const std::string& path, const cv::Mat& rgb) {
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", bgr, bytes)) fail("cannot encode '{}' as PNG", path);
  writeFileAtomic(path, std::string(bytes.begin(), bytes.end()));
}

struct GenerateOptions {
  std::string scenes, kind = "exploration", preset = "quick", out;
  uint64_t seed = 0;
  int threads = 0;
  bool export_images = false;
};

void generateShortestPath(const GenerateOptions& o) {
  if (o.export_images) fail("--export-images is for exploration sets (LAVN's layout), not --kind shortest-path");
  demos::ShortestPathRequest req;
  req.preset = demos::shortestPathPreset(o.preset);
  req.out = o.out;
  req.seed = o.seed;
  req.threads = o.threads;
  const std::vector<demos::DemoScene> scenes = demos::loadTrainHomes(o.scenes, req.preset.scenes);
  const demos::DemoSummary sum = demos::generateShortestPathDemos(scenes, req);
  std::printf("wrote %d shortest-path episodes, %lld steps (%s preset, seed %llu) to %s in %.1f s\n", sum.trajectories,
              sum.decisions, req.preset.name.c_str(), static_cast<unsigned long long>(o.seed), o.out.c_str(),
              sum.seconds);
}

void generate(const GenerateOptions& o) {
  if (o.kind == "shortest-path") return generateShortestPath(o);
  if (o.kind != "exploration") fail("--kind '{}' is not exploration or shortest-path", o.kind);
  const demos::DemoPreset preset = demos::demoPreset(o.preset);
  const std::vector<demos::DemoScene> scenes = demos::loadTrainHomes(o.scenes, preset.scenes);
  demos::DemoRequest req;
  req.out = o.out;
  req.preset = preset;
  req.seed = o.seed;
  req.threads = o.threads;
  const demos::DemoSummary sum = demos::generateDemos(scenes, req);
  std::printf("wrote %d trajectories, %lld decisions, %lld actions (%s preset, seed %llu) to %s in %.1f s (%.0f decisions/s)\n",
              sum.trajectories, sum.decisions, sum.actions, preset.name.c_str(),
              static_cast<unsigned long long>(o.seed), o.out.c_str(), sum.seconds,
              sum.seconds > 0 ? sum.decisions / sum.seconds : 0.0);
  if (!o.export_images) return;
  const demos::LavnExportSummary ex = demos::exportLavn(o.out, scenes, o.threads);
  std::printf("exported %lld frames of %d trajectories (LAVN layout, traj_*/) in %.1f s (%.0f frames/s)\n", ex.frames,
              ex.trajectories, ex.seconds, ex.seconds > 0 ? ex.frames / ex.seconds : 0.0);
}

struct BenchOptions {
  std::string scenes, out = "demos-bench";
  int threads = 0, workers = 0, passes = 5, width = 128, height = 96;
  bool json = false;
};

/// Generation speed (quick preset) and how fast a trainer is served the
/// set's frames: every decision re-rendered as RGB-D at width x height.
void bench(const BenchOptions& o) {
  const std::vector<demos::DemoScene> scenes = demos::loadTrainHomes(o.scenes, demos::demoPreset("quick").scenes);
  demos::DemoRequest req;
  req.out = o.out;
  req.preset = demos::demoPreset("quick");
  req.threads = o.threads;
  const demos::DemoSummary sum = demos::generateDemos(scenes, req);
  // Served as a trainer reads them: shuffled batches of 32, rendered ahead
  // on `workers` threads.
  std::map<std::string, demos::FrameScene> frame_scenes;
  for (const auto& s : scenes) frame_scenes[s.id] = {s.hash, s.scene};
  const demos::DemoFrames data(demos::DemoFrames::readSet(o.out), frame_scenes);
  std::vector<std::vector<size_t>> batches;
  std::mt19937_64 rng(mixSeed(7));
  for (int pass = 0; pass < o.passes; ++pass)
    for (auto& b : splitBatches(sampleOrder(data.size(), &rng), 32)) batches.push_back(std::move(b));
  const ThreadBudget budget = planThreadBudget(o.workers, 0);
  sim::CameraSpec camera;
  camera.width = o.width;
  camera.height = o.height;
  sim::Renderer::planThreads(budget.per_worker, camera);
  long long frames = 0;
  double checksum = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  {
    demos::FramePrefetcher loader(data, batches, o.width, o.height, budget.workers);
    ImageBatch batch;
    const size_t plane = static_cast<size_t>(o.width) * static_cast<size_t>(o.height);
    while (loader.next(batch)) {
      frames += static_cast<long long>(batch.count());
      for (size_t k = 0; k < batch.count(); ++k)
        checksum += batch.rgbd[k * 4 * plane + 3 * plane + plane / 2 + static_cast<size_t>(o.width) / 2];
    }
  }
  const double render_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::ordered_json j;
  j["trajectories"] = sum.trajectories;
  j["decisions"] = sum.decisions;
  j["decisions_per_second"] = sum.seconds > 0 ? sum.decisions / sum.seconds : 0.0;
  j["frame_size"] = {o.width, o.height};
  j["frames"] = frames;
  j["frames_per_second"] = render_s > 0 ? frames / render_s : 0.0;
  j["render_workers"] = budget.workers;
  j["passes"] = o.passes;
  j["depth_checksum"] = checksum;
  std::printf("%s\n", o.json ? j.dump().c_str() : j.dump(2).c_str());
}

struct StatsOptions {
  std::string dir, heatmap;  ///< heatmap "" = DIR/click_heatmap.png
  bool json = false;
};

void stats(const StatsOptions& o) {
  long long frames = 0, actions = 0, forward = 0, collisions = 0, left = 0, right = 0;
  // Decisions by what the Det rule made of their click: the mix to tune the expert by.
  long long only_forward = 0, turn_forward = 0, only_turn = 0, none = 0;
  double coverage = 0.0;
  std::vector<agents::Click> clicks;
  const std::vector<std::string> files = demos::demoFiles(o.dir);
  for (const std::string& f : files) {
    const demos::Trajectory t = demos::readTrajectory(f);
    coverage += t.coverage;
    frames += static_cast<long long>(t.decisions.size());
    for (const demos::Decision& d : t.decisions) {
      clicks.push_back(d.click);
      bool turned = false, moved = false;
      for (int i = 0; i < d.actions.count; ++i) {
        ++actions;
        forward += d.actions[i] == sim::Action::MoveForward;
        left += d.actions[i] == sim::Action::TurnLeft;
        right += d.actions[i] == sim::Action::TurnRight;
        collisions += d.collided[static_cast<size_t>(i)];
        turned |= d.actions[i] == sim::Action::TurnLeft || d.actions[i] == sim::Action::TurnRight;
        moved |= d.actions[i] == sim::Action::MoveForward;
      }
      if (moved)
        ++(turned ? turn_forward : only_forward);
      else
        ++(turned ? only_turn : none);
    }
  }
  const std::array<int, 2> size = demos::demoClickSize(o.dir);
  const std::string heatmap = o.heatmap.empty() ? (fs::path(o.dir) / "click_heatmap.png").string() : o.heatmap;
  writePngAtomic(heatmap, demos::clickHeatmap(clicks, size[0], size[1]));
  nlohmann::ordered_json j;
  j["trajectories"] = files.size();
  j["frames"] = frames;
  j["actions"] = {{"move_forward", forward}, {"turn_left", left}, {"turn_right", right}};
  j["coverage_mean"] = files.empty() ? 0.0 : coverage / static_cast<double>(files.size());
  j["collision_rate"] = forward ? static_cast<double>(collisions) / static_cast<double>(forward) : 0.0;
  j["forward_fraction"] = actions ? static_cast<double>(forward) / static_cast<double>(actions) : 0.0;
  j["decisions_by_actions"] = {
      {"forward", only_forward}, {"turn_forward", turn_forward}, {"turn", only_turn}, {"none", none}};
  j["heatmap"] = heatmap;
  std::printf("%s\n", o.json ? j.dump().c_str() : j.dump(2).c_str());
}

}  // namespace

void registerBenchDemosCommand(CLI::App& bench_group) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* cmd = bench_group.add_subcommand("demos", "demonstration generation decisions/s and frames served/s");
  cmd->add_option("--scenes", o->scenes, "directory of train homes (.glb)")->required();
  cmd->add_option("--out", o->out, "where the quick set is written")->capture_default_str();
  cmd->add_option("--threads", o->threads, "generation threads (0 = one per core)")->capture_default_str();
  cmd->add_option("--workers", o->workers, "frame-rendering threads of the loader (0 = one per core)")->capture_default_str();
  cmd->add_option("--passes", o->passes, "epochs of the set served (renderers are made once)")->capture_default_str();
  cmd->add_option("--width", o->width, "frame width served to a trainer")->capture_default_str();
  cmd->add_option("--height", o->height, "frame height served to a trainer")->capture_default_str();
  cmd->add_flag("--json", o->json, "one JSON line");
  cmd->callback([o] { bench(*o); });
}

void registerDemosCommand(CLI::App& app) {
  CLI::App* demos = app.add_subcommand("demos", "point-click exploration demonstrations in train homes");
  demos->require_subcommand(1);
  auto g = std::make_shared<GenerateOptions>();
  CLI::App* gen = demos->add_subcommand(
      "generate", "explore train homes with the click expert, or walk image-goal episodes there by shortest path");
  gen->add_option("--scenes", g->scenes, "directory of train homes (.glb; test homes are refused)")->required();
  gen->add_option("--kind", g->kind, "exploration (point clicks) or shortest-path (episodes walked, for BC)")
      ->capture_default_str();
  gen->add_option("--preset", g->preset,
                  "exploration: quick (6 trajectories, 3 homes) or paper (117); shortest-path: quick (12 episodes), "
                  "cpu (3,000) or paper (5,004)")
      ->capture_default_str();
  gen->add_option("--seed", g->seed, "seed of starts and clicks")->capture_default_str();
  gen->add_option("--threads", g->threads, "worker threads (0 = one per core)")->capture_default_str();
  gen->add_option("--out", g->out, "output directory")->required();
  gen->add_flag("--export-images", g->export_images,
                "also write LAVN-layout folders traj_<scene>_<k>/ (640x480 RGB jpg, 16-bit depth mm png, worker_graph.json)");
  gen->callback([g] { generate(*g); });
  auto so = std::make_shared<StatsOptions>();
  CLI::App* st = demos->add_subcommand(
      "stats", "trajectories, frames, actions, coverage, collisions of a set, and a heat map of its clicks");
  st->add_option("DIR", so->dir, "demonstration set")->required();
  st->add_option("--heatmap", so->heatmap, "click heat map PNG (default DIR/click_heatmap.png)");
  st->add_flag("--json", so->json, "one JSON line");
  st->callback([so] { stats(*so); });
  auto sh = std::make_shared<demos::DemoSheetRequest>();
  CLI::App* show = demos->add_subcommand(
      "show", "contact sheet of every k-th frame of a trajectory with its click, next to the top-down path");
  show->add_option("DIR", sh->set_dir, "demonstration set")->required();
  show->add_option("--trajectory", sh->trajectory, "trajectory index in the manifest (0 = trajectory_0000.json)")
      ->required();
  show->add_option("--scenes", sh->scenes, "directory holding the trajectory's home (checked by file hash)")
      ->required();
  show->add_option("--out", sh->out, "sheet PNG")->required();
  show->add_option("--every", sh->every, "show every k-th decision (default: about 24 frames)");
  show->callback([sh] {
    const int n = demos::writeDemoSheet(*sh);
    std::printf("wrote %s (%d frames)\n", sh->out.c_str(), n);
  });
}

}  // namespace navbench::app
