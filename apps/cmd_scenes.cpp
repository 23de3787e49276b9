// `navbench scenes generate` and `navbench scenes topdown`.
#include "apps/Commands.h"
#include "eval/MapOverlay.h"
#include "nav/NavigableSpace.h"
#include "scenes/MeshLoader.h"
#include "scenes/SceneSet.h"
#include "scenes/TopDown.h"
#include "core/Error.h"
#include "sim/ImageIO.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

namespace navbench::app {

using namespace navbench::eval;  // the evaluator library serves every command
namespace fs = std::filesystem;

namespace {

struct GenerateArgs {
  std::string set;
  int count = -1;
  std::string out;
  bool json = false;
};

void runGenerate(const GenerateArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  size_t generated = 0, skipped = 0;
  const auto entries = scenes::generateSceneSet(a.set, a.count, a.out, [&](size_t done, size_t total, const scenes::GeneratedEntry& e) {
    (e.skipped ? skipped : generated)++;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double rate = done / std::max(elapsed, 1e-9);
    const double eta = (total - done) / std::max(rate, 1e-9);
    if (e.skipped) {
      std::fprintf(stderr, "[%zu/%zu] %s: up to date, skipped (%.1f homes/s, ETA %.0f s)\n", done, total, e.name.c_str(), rate, eta);
    } else {
      std::fprintf(stderr, "[%zu/%zu] %s: %zu triangles, %.2f MB, %.2f s (%.1f homes/s, ETA %.0f s)\n", done, total, e.name.c_str(),
                   e.triangles, e.glb_bytes / 1e6, e.seconds, rate, eta);
    }
  });
  const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (a.json) {
    nlohmann::json homes = nlohmann::json::array();
    for (const auto& e : entries) {
      homes.push_back({{"name", e.name}, {"glb", e.glb_path}, {"skipped", e.skipped}, {"triangles", e.triangles},
                       {"glb_bytes", e.glb_bytes}, {"seconds", e.seconds}});
    }
    std::cout << nlohmann::json{{"set", a.set}, {"out", a.out}, {"generated", generated}, {"skipped", skipped},
                                {"seconds", total_s}, {"homes", homes}}
                     .dump(1)
              << "\n";
  } else {
    std::fprintf(stderr, "scene set '%s': %zu generated, %zu up to date, in %s (%.1f s)\n", a.set.c_str(), generated, skipped,
                 a.out.c_str(), total_s);
  }
}

struct TopDownArgs {
  std::string scene;
  std::string up = "y";
  std::string out;
  float resolution = 0.02f;
  bool navigable = true;  ///< overlay navigable area and islands
};

void runTopDown(const TopDownArgs& a) {
  const scenes::UpAxis up = scenes::parseUpAxis(a.up);
  if (!(a.resolution > 0.001f && a.resolution < 1.0f)) fail("--resolution {} out of range (0.001, 1) meters per pixel", a.resolution);
  const sim::Scene scene = scenes::loadScene(a.scene, up);
  scenes::TopDownOptions opt;
  opt.meters_per_pixel = a.resolution;
  scenes::TopDownMap map = scenes::renderTopDown(scene, opt);
  if (a.navigable) {
    const auto space = nav::NavigableSpace::build(scene);
    const int islands = overlayNavigable(map, *space);
    std::fprintf(stderr, "navigable: %.1f m^2 on %zu level(s), %d island(s) on this floor (largest green)\n",
                 space->navigableArea(), space->levels().size(), islands);
  }
  // A generated home's sidecar adds room names and free standing positions.
  const fs::path side = fs::path(a.scene).replace_extension(".json");
  std::error_code ec;
  if (fs::is_regular_file(side, ec)) {
    try {
      const scenes::Sidecar s = scenes::readSidecar(side.string());
      for (const auto& r : s.rooms) {
        scenes::drawPoint(map, r.free_position, cv::Scalar(30, 120, 230), 5);
        const cv::Point2f px = map.transform.toPixel(r.free_position);
        cv::putText(map.rgb, r.name, cv::Point(static_cast<int>(px.x) + 8, static_cast<int>(px.y) + 4), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                    cv::Scalar(20, 20, 20), 1, cv::LINE_AA);
      }
    } catch (const Error& e) {
      std::fprintf(stderr, "navbench: warning: ignoring sidecar: %s\n", e.what());
    }
  }
  sim::writePng(a.out, map.rgb);
  std::fprintf(stderr, "top-down map of '%s' (%zu triangles, floor at y = %.2f m, %.3f m/px, %dx%d) -> %s\n", a.scene.c_str(),
               scene.triangleCount(), map.floor_y, map.transform.meters_per_pixel, map.rgb.cols, map.rgb.rows, a.out.c_str());
}

}  // namespace

void registerScenesCommands(CLI::App& app) {
  CLI::App* scenes = app.add_subcommand("scenes", "generate the built-in scene sets, draw top-down maps");
  scenes->require_subcommand(1);

  auto gen = std::make_shared<GenerateArgs>();
  CLI::App* g = scenes->add_subcommand("generate", "generate a built-in scene set as .glb + .json sidecars (skips up-to-date homes)");
  g->add_option("--set", gen->set, "scene set: test (14 homes) or train (50 by default)")->required();
  g->add_option("--count", gen->count, "number of homes (the first N of the set)");
  g->add_option("--out", gen->out, "output directory")->required();
  g->add_flag("--json", gen->json, "print a JSON summary on stdout");
  g->callback([gen] { runGenerate(*gen); });

  auto td = std::make_shared<TopDownArgs>();
  CLI::App* t = scenes->add_subcommand("topdown", "write a top-down map (PNG) of a scene");
  t->add_option("--scene", td->scene, "scene file (.glb, .gltf, .obj, .ply, ...)")->required();
  t->add_option("--up", td->up, "up axis of the file: y or z (default y)");
  t->add_option("--out", td->out, "output PNG")->required();
  t->add_option("--resolution", td->resolution, "meters per pixel (default 0.02)");
  t->add_flag("!--no-navigable", td->navigable, "do not overlay the navigable area and its islands");
  t->callback([td] { runTopDown(*td); });
}

}  // namespace navbench::app
