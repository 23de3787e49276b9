#include "eval/BenchmarkData.h"

#include "episodes/Dataset.h"
#include "episodes/EpisodeGenerator.h"
#include "scenes/SceneSet.h"
#include "core/Error.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <unistd.h>

namespace fs = std::filesystem;

namespace navbench::eval {

namespace {
constexpr const char* kCompleteStamp = "COMPLETE";
}

BenchmarkData prepareBenchmarkData(const BenchmarkDataRequest& req, const std::shared_ptr<SceneCache>& cache) {
  // Validates the preset name before any work.
  const episodes::SplitQuotas quotas = episodes::presetQuotas(req.preset);
  BenchmarkData data;
  const fs::path root(req.data_dir);
  data.scenes_dir = (root / "scenes").string();
  const auto t0 = std::chrono::steady_clock::now();
  const episodes::GeneratorShard& shard = req.shard;
  const bool lead = shard.rank == 0;
  const auto barrier = [&] {
    if (shard.ranks > 1) shard.barrier();
  };

  if (!lead) barrier();  // rank 0 makes the homes; the others then find them there
  const auto generated = scenes::generateSceneSet(
      "test", req.scene_count, data.scenes_dir,
      [&](size_t done, size_t total, const scenes::GeneratedEntry& e) {
        if (!req.quiet && !e.skipped) {
          std::fprintf(stderr, "navbench: scenes %zu/%zu: %s (%zu triangles, %.1f s)\n", done, total,
                       e.name.c_str(), e.triangles, e.seconds);
        }
      });
  for (const auto& e : generated) data.generated_scenes |= !e.skipped;
  if (lead) barrier();

  const fs::path episodesDir =
      root / "episodes" / fmt::format("{}-s{}-n{}", req.preset, req.seed, generated.size());
  data.episodes_dir = episodesDir.string();
  if (fs::exists(episodesDir / kCompleteStamp)) return data;

  if (!req.quiet && lead) {
    std::fprintf(stderr, "navbench: generating the %s episode set over %zu homes ...\n", req.preset.c_str(),
                 generated.size());
  }
  std::shared_ptr<SceneCache> scenes =
      cache ? cache : std::make_shared<SceneCache>(scenes::UpAxis::Y, sim::AgentShape{});
  std::vector<episodes::GeneratorScene> genScenes;
  for (const auto& e : generated) {
    if (!shard.owns(genScenes.size())) {  // another rank's home
      genScenes.push_back({fs::path(e.glb_path).filename().string(), nullptr, nullptr, nullptr});
      continue;
    }
    const auto res = scenes->get(e.glb_path);
    genScenes.push_back({fs::path(e.glb_path).filename().string(), res->scene, res->collision, res->geodesic});
  }
  episodes::GeneratorConfig config;
  config.quotas = quotas;
  config.seed = req.seed;
  config.threads = req.threads;
  episodes::EpisodeGenerator generator(config);
  int lastPercent = -1;
  const auto eps = generator.generate(genScenes, [&](int done, int total) {
    const int share = std::max(total / shard.ranks, 1), percent = std::min(100 * done / share, 100);
    if (!req.quiet && lead && percent / 10 != lastPercent / 10) {
      lastPercent = percent;
      if (shard.ranks > 1)
        std::fprintf(stderr, "navbench: episodes %d of ~%d in rank 0's homes\n", done, total / shard.ranks);
      else
        std::fprintf(stderr, "navbench: episodes %d/%d\n", done, total);
    }
  }, shard);
  if (!lead) {  // rank 0 writes the dataset every rank holds
    barrier();
    return data;
  }
  int missing = 0;
  for (int m : generator.shortfall()) missing += m;
  if (missing > 0 && !req.quiet) {
    std::fprintf(stderr, "navbench: warning: %d episodes of the %s preset could not be placed in these homes\n",
                 missing, req.preset.c_str());
  }
  // Write beside the final place, then rename: a kill leaves no half dataset.
  const fs::path tmp = episodesDir.string() + fmt::format(".tmp{}", ::getpid());
  fs::remove_all(tmp);
  episodes::writeDataset(tmp.string(), eps);
  std::ofstream(tmp / kCompleteStamp) << fmt::format("preset {} seed {} homes {} episodes {}\n", req.preset,
                                                     req.seed, generated.size(), eps.size());
  fs::remove_all(episodesDir);
  fs::create_directories(episodesDir.parent_path());
  fs::rename(tmp, episodesDir);
  data.generated_episodes = true;
  barrier();
  if (!req.quiet) {
    std::fprintf(stderr, "navbench: data ready in %.1f s\n",
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return data;
}

}  // namespace navbench::eval
