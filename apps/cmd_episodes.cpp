// `navbench episodes generate|stats|validate`: NRNS-protocol episode datasets.
#include "apps/Commands.h"
#include "apps/Mpi.h"
#include "eval/SceneCache.h"
#include "episodes/Dataset.h"
#include "episodes/DatasetStats.h"
#include "episodes/EpisodeGenerator.h"
#include "scenes/MeshLoader.h"
#include "core/Error.h"
#include "core/Progress.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>

namespace navbench::app {

using namespace navbench::eval;  // the evaluator library serves every command

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Scene files directly in `dir` (.glb, .gltf, .obj, .ply), sorted by name.
std::vector<fs::path> sceneFiles(const std::string& dir) {
  if (!fs::is_directory(dir)) fail("--scenes {}: directory not found", dir);
  std::vector<fs::path> out;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    std::string ext = entry.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext == ".glb" || ext == ".gltf" || ext == ".obj" || ext == ".ply") out.push_back(entry.path());
  }
  std::sort(out.begin(), out.end());
  if (out.empty()) fail("--scenes {}: no scene files (.glb, .gltf, .obj, .ply) found", dir);
  return out;
}

struct GenerateOptions {
  std::string scenes_dir;
  std::string preset = "quick";
  uint64_t seed = 0;
  std::string out_dir;
  std::string up = "y";
  int threads = 0;
  bool json = false;
  bool mpi = false;
};

/// "rank R/N: " in front of a rank's own lines under MPI, "" alone.
std::string rankPrefix(const episodes::GeneratorShard& shard) {
  return shard.ranks > 1 ? fmt::format("rank {}/{}: ", shard.rank, shard.ranks) : "";
}

/// The generator's scenes, in file order; only this rank's are loaded (the
/// cache owns them for the whole run), the others keep just their names.
std::vector<episodes::GeneratorScene> prepareScenes(const std::vector<fs::path>& files,
                                                    const episodes::GeneratorShard& shard, SceneCache& cache) {
  const std::string who = rankPrefix(shard);
  std::vector<episodes::GeneratorScene> scenes;
  for (size_t i = 0; i < files.size(); ++i) {
    if (!shard.owns(i)) {
      scenes.push_back({files[i].filename().string(), nullptr, nullptr, nullptr});
      continue;
    }
    const auto res = cache.get(files[i].string());
    scenes.push_back({files[i].filename().string(), res->scene, res->collision, res->geodesic});
    std::fprintf(stderr, "navbench: %sscene %zu/%zu %s ready (%.1f s: navigable %.1f m^2, %zu islands)\n",
                 who.c_str(), i + 1, files.size(), files[i].filename().c_str(), res->load_seconds,
                 res->space->navigableArea(), res->space->islands().size());
  }
  return scenes;
}

/// Progress on stderr every 2 s and at the end. Under MPI a rank only sees
/// its own scenes, so it reports its share of the total and no ETA.
episodes::GeneratorProgress generationProgress(const episodes::GeneratorShard& shard, Clock::time_point t1) {
  auto last = std::make_shared<Clock::time_point>(Clock::now() - std::chrono::seconds(10));
  return [ranks = shard.ranks, t1, last, who = rankPrefix(shard)](int done, int total) {
    const auto now = Clock::now();
    if (done < total && now - *last < std::chrono::seconds(2)) return;
    *last = now;
    const double elapsed = secondsSince(t1);
    const double rate = elapsed > 0 ? done / elapsed : 0.0;
    const double eta = rate > 0 ? (total - done) / rate : -1.0;
    if (ranks > 1) {
      std::fprintf(stderr, "navbench: %sepisodes %d of ~%d, %.2f episodes/s, elapsed %s\n", who.c_str(), done,
                   total / ranks, rate, shortDuration(elapsed).c_str());
      return;
    }
    std::fprintf(stderr, "navbench: episodes %d/%d (%.1f%%), %.2f episodes/s, elapsed %s, ETA %s\n", done, total,
                 total > 0 ? 100.0 * done / total : 100.0, rate, shortDuration(elapsed).c_str(),
                 shortDuration(eta).c_str());
  };
}

/// generation.json: provenance beside the split files. No clock values, so
/// the same seed and scenes give a byte-identical directory.
nlohmann::ordered_json generationManifest(const GenerateOptions& o, const episodes::GeneratorConfig& config,
                                          const std::vector<episodes::GeneratorScene>& scenes,
                                          const std::vector<episodes::Episode>& eps,
                                          const episodes::SplitQuotas& shortfall) {
  nlohmann::ordered_json manifest;
  manifest["generator"] = "navbench episodes generate";
  manifest["protocol"] = "NRNS generate_test_instances.py";
  manifest["preset"] = o.preset;
  manifest["seed"] = o.seed;
  manifest["up"] = o.up;
  nlohmann::ordered_json scene_list = nlohmann::ordered_json::array();
  for (const auto& s : scenes) scene_list.push_back(s.scene_id);
  manifest["scenes"] = scene_list;
  nlohmann::ordered_json splits = nlohmann::ordered_json::array();
  for (const auto& split : episodes::kAllSplits) {
    int n = 0;
    for (const auto& e : eps) n += e.split() == split ? 1 : 0;
    const int k = split.index();
    splits.push_back({{"path_type", pathTypeName(split.path_type)},
                      {"difficulty", difficultyName(split.difficulty)},
                      {"file", fs::relative(episodes::splitPath(o.out_dir, split), o.out_dir).string()},
                      {"wanted", config.quotas[k]},
                      {"episodes", n},
                      {"shortfall", shortfall[k]}});
  }
  manifest["splits"] = splits;
  manifest["episodes"] = eps.size();
  return manifest;
}

void runGenerate(const GenerateOptions& o) {
  const auto t0 = Clock::now();
  episodes::GeneratorConfig config;
  config.quotas = episodes::presetQuotas(o.preset);  // validates the name first
  config.seed = o.seed;
  config.threads = o.threads;
  const scenes::UpAxis up = scenes::parseUpAxis(o.up);
  const auto files = sceneFiles(o.scenes_dir);
  const episodes::GeneratorShard shard = o.mpi ? mpiGeneratorShard() : episodes::GeneratorShard{};
  SceneCache cache(up, config.sim.agent);
  const std::vector<episodes::GeneratorScene> scenes = prepareScenes(files, shard, cache);
  const double prepare_seconds = secondsSince(t0);

  const auto t1 = Clock::now();
  episodes::EpisodeGenerator generator(config);
  const auto eps = generator.generate(scenes, generationProgress(shard, t1), shard);
  const double generate_seconds = secondsSince(t1);
  if (shard.rank != 0) return;  // every rank holds the same episodes; rank 0 writes them
  episodes::writeDataset(o.out_dir, eps);
  const nlohmann::ordered_json manifest = generationManifest(o, config, scenes, eps, generator.shortfall());
  std::ofstream(fs::path(o.out_dir) / "generation.json") << manifest.dump(2) << "\n";

  int missing = 0;
  for (const auto& split : episodes::kAllSplits) missing += generator.shortfall()[split.index()];
  if (missing > 0) {
    std::fprintf(stderr, "navbench: warning: %d episodes of the %s preset could not be placed in these scenes\n",
                 missing, o.preset.c_str());
  }
  if (o.json) {
    nlohmann::ordered_json j = manifest;
    j["out"] = o.out_dir;
    j["ranks"] = shard.ranks;
    j["prepare_seconds"] = prepare_seconds;
    j["generate_seconds"] = generate_seconds;
    j["episodes_per_second"] = generate_seconds > 0 ? eps.size() / generate_seconds : 0.0;
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    std::printf("wrote %zu episodes (%s preset, seed %llu, %zu scenes) to %s in %s (scene preparation %s)\n",
                eps.size(), o.preset.c_str(), static_cast<unsigned long long>(o.seed), scenes.size(),
                o.out_dir.c_str(), shortDuration(generate_seconds + prepare_seconds).c_str(),
                shortDuration(prepare_seconds).c_str());
  }
}

void runStats(const std::string& dir, bool json) {
  const auto eps = episodes::readDataset(dir);
  const auto stats = episodes::computeStats(eps);
  std::printf("%s\n", json ? episodes::statsToJson(stats).c_str() : episodes::formatStats(stats).c_str());
}

void runValidate(const std::string& dir, const std::string& scenes_dir, const std::string& up_text) {
  const scenes::UpAxis up = scenes::parseUpAxis(up_text);
  SceneCache cache(up, sim::AgentShape{});
  size_t total = 0;
  std::map<std::string, int> scene_count;
  for (const auto& [split, file] : episodes::listSplitFiles(dir)) {
    const auto eps = episodes::readSplitFile(file, split);
    // Group by scene so each scene's map is used for all its episodes at once.
    std::map<std::string, std::vector<episodes::Episode>> by_scene;
    for (const auto& e : eps) by_scene[episodes::resolveScenePath(e, scenes_dir, file)].push_back(e);
    for (const auto& [path, list] : by_scene) {
      const auto res = cache.get(path);
      episodes::validateNavigable(list, *res->space, file);
      scene_count[path] += static_cast<int>(list.size());
    }
    total += eps.size();
  }
  if (total == 0 && episodes::listSplitFiles(dir).empty()) episodes::readDataset(dir);  // names the problem
  std::printf("ok: %zu episodes in %zu scenes: every scene found, every start and goal navigable\n", total,
              scene_count.size());
}

}  // namespace

void registerEpisodesCommand(CLI::App& app) {
  CLI::App* group = app.add_subcommand("episodes", "image-goal episode datasets (NRNS protocol and layout)");
  group->require_subcommand(1);

  auto gen = std::make_shared<GenerateOptions>();
  CLI::App* g = group->add_subcommand("generate", "generate episodes over the scenes of a directory");
  g->add_option("--scenes", gen->scenes_dir, "directory of scene files (.glb/.gltf/.obj/.ply)")->required();
  g->add_option("--preset", gen->preset,
                "paper (1000 per split, straight-hard 806), medium (100 per split) or quick (10 per split)")
      ->required();
  g->add_option("--seed", gen->seed, "random seed (same seed and scenes -> same files)");
  g->add_option("--out", gen->out_dir, "output dataset directory")->required();
  g->add_option("--up", gen->up, "up axis of the scene files: y or z");
  g->add_option("--threads", gen->threads, "scenes generated in parallel (0 = all cores; result is identical)");
  g->add_flag("--json", gen->json, "print a machine-readable summary");
  g->add_flag("--mpi", gen->mpi, "under mpirun: the scenes shared by the ranks; rank 0 writes the same files");
  g->callback([gen]() { runOnRanks(gen->mpi, [&] { runGenerate(*gen); }); });

  auto stats_dir = std::make_shared<std::string>();
  auto stats_json = std::make_shared<bool>(false);
  CLI::App* s = group->add_subcommand("stats", "counts and distance/ratio histograms per split");
  s->add_option("dir", *stats_dir, "dataset directory (DIR/straight/test_easy.json.gz ...)")->required();
  s->add_flag("--json", *stats_json, "machine-readable output");
  s->callback([stats_dir, stats_json]() { runStats(*stats_dir, *stats_json); });

  struct ValidateOptions {
    std::string dir, scenes_dir, up = "y";
  };
  auto val = std::make_shared<ValidateOptions>();
  CLI::App* v = group->add_subcommand("validate", "check a dataset against its scenes (found, navigable)");
  v->add_option("dir", val->dir, "dataset directory")->required();
  v->add_option("--scenes", val->scenes_dir, "directory the scene ids resolve against")->required();
  v->add_option("--up", val->up, "up axis of the scene files: y or z");
  v->callback([val]() { runValidate(val->dir, val->scenes_dir, val->up); });
}

}  // namespace navbench::app
