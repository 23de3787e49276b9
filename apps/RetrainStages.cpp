#include "apps/RetrainStages.h"

#include "core/Error.h"
#include "core/FileHash.h"
#include "episodes/EpisodeGenerator.h"
#include "scenes/HomeGenerator.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>

namespace fs = std::filesystem;

namespace navbench::app {

namespace {

// Reference seconds on the 2-core VM the committed results come from
// (results/*/README.md); `cpu` from those runs, `quick` from the pipeline
// test (which cuts BC's and NRNS's epochs to 2 and DD-PPO to 2,048 steps),
// `paper` scaled from `cpu` by the presets' sizes (rough: never run).
struct Reference {
  double homes_per_home, explore, shortest_path, episodes, hlm, feudalnav, waynets, bc_gru, bc_metric_map, nrns;
  double ddppo_steps_per_s;
};
Reference reference(const std::string& train_preset) {
  if (train_preset == "quick") return {0.4, 5, 5, 1.5, 10, 12, 8, 4, 7, 6, 340};
  if (train_preset == "cpu") return {2, 120, 36, 30, 1800, 931, 1208, 541, 461, 877, 600};
  return {2, 120, 60, 30, 1800 * 60, 931 * 60, 1208 * 60, 541 * 20, 461 * 20, 877 * 20, 150};
}

/// Seconds an evaluation row takes here: 1.8 s a test episode (Table 1's
/// learned rows on `medium`, 600 episodes in about 1,100 s with 2 threads),
/// in proportion to a cut --max-steps (most rows' episodes run to the end).
double evalSeconds(const RetrainOptions& o, const std::string& preset, size_t rows) {
  const int per_split = preset == "quick" ? 10 : preset == "medium" ? 100 : 968;
  const int n = o.limit > 0 ? std::min(o.limit, per_split) : per_split;
  return 1.8 * 6 * n * static_cast<double>(rows) * std::min(1.0, static_cast<double>(o.max_steps) / kMaxEpisodeSteps);
}

/// DIR/train/<name>: symbolic links to the homes of DIR/train/homes that are
/// (`held_out`) or are not validation homes: every tenth (train_009,
/// train_019, ...), or the last one of fewer than ten.
void linkHomes(const fs::path& dir, const std::string& name, bool held_out) {
  std::vector<std::string> homes;
  for (const auto& e : fs::directory_iterator(dir / "train" / "homes"))
    if (e.path().extension() == ".glb") homes.push_back(e.path().stem().string());
  std::sort(homes.begin(), homes.end());
  if (homes.size() < 2)
    fail("retrain: '{}' holds {} train homes; two or more are needed", (dir / "train/homes").string(), homes.size());
  const fs::path to = dir / "train" / name;
  fs::remove_all(to);
  fs::create_directories(to);
  for (size_t i = 0; i < homes.size(); ++i) {
    const bool val = homes.size() >= 10 ? i % 10 == 9 : i + 1 == homes.size();
    if (val != held_out) continue;
    for (const char* ext : {".glb", ".json"}) {
      const std::string file = homes[i] + ext;
      if (fs::exists(dir / "train" / "homes" / file)) fs::create_symlink(fs::path("..") / "homes" / file, to / file);
    }
  }
}

/// What the stages are built from; each part of the pipeline adds its own.
/// Commands run inside DIR, so every path is relative to it and a moved DIR
/// keeps its keys.
struct Plan {
  const RetrainOptions& o;
  std::string tp;  ///< the train preset
  Reference ref;
  fs::path dir;
  bool quick;
  std::string threads, batch;
  std::vector<Stage> stages;

  /// A generator (homes, demonstrations, episodes, the report): a killed one
  /// runs afresh.
  Stage& generator(std::string name, std::string summary, std::vector<std::string> inputs,
                   std::vector<std::string> cmd, const std::string& out, double est) {
    Stage st;
    st.name = std::move(name);
    st.summary = std::move(summary);
    st.inputs = std::move(inputs);
    st.command = std::move(cmd);
    st.output = (dir / out).string();
    st.estimate_s = est;
    st.restart_when_killed = true;
    stages.push_back(std::move(st));
    return stages.back();
  }

  /// A command that continues a killed attempt with --resume.
  Stage& resumable(std::string name, std::string summary, std::vector<std::string> inputs,
                   std::vector<std::string> cmd, const std::string& out, double est) {
    Stage& st = generator(std::move(name), std::move(summary), std::move(inputs), std::move(cmd), out, est);
    st.resume_args = {"--resume"};
    st.restart_when_killed = false;
    return st;
  }

  /// `episodes generate` in `scenes` (it shards over ranks).
  Stage& episodes(std::string name, std::string summary, std::vector<std::string> inputs, const std::string& scenes,
                  const std::string& preset, const std::string& seed, const std::string& out, double est) {
    Stage& st = generator(std::move(name), std::move(summary), std::move(inputs),
                          {"episodes", "generate", "--scenes", scenes, "--preset", preset, "--seed", seed, "--out", out},
                          out, est);
    st.shards = true;
    st.runtime_args = {"--threads", threads};
    return st;
  }

  /// A trainer in the train homes on the train preset.
  Stage& trainer(std::string name, std::string summary, std::vector<std::string> inputs, std::vector<std::string> cmd,
                 const std::string& out, double est) {
    cmd.insert(cmd.end(), {"--scenes", "train/homes", "--preset", tp, "--out", out});
    if (o.train_epochs > 0 && (cmd[1].rfind("bc_", 0) == 0 || cmd[1] == "nrns"))
      cmd.insert(cmd.end(), {"--epochs", std::to_string(o.train_epochs)});  // the trainers that take --epochs
    Stage& st = resumable(std::move(name), std::move(summary), std::move(inputs), std::move(cmd), out, est);
    st.runtime_args = {"--threads", threads};
    return st;
  }

  /// A reproduce run on the test data of `preset`; it shards over ranks.
  Stage& evaluation(std::string name, std::string summary, std::vector<std::string> inputs,
                    std::vector<std::string> cmd, const std::string& preset, const std::string& out, double est) {
    cmd.insert(cmd.end(), {"--preset", preset, "--data", "data", "--out", out});
    if (o.limit > 0) cmd.insert(cmd.end(), {"--limit", std::to_string(o.limit)});
    // Only when cut, so the protocol's runs keep the keys they were made with.
    if (o.max_steps != kMaxEpisodeSteps) cmd.insert(cmd.end(), {"--max-steps", std::to_string(o.max_steps)});
    Stage& st = resumable(std::move(name), std::move(summary), std::move(inputs), std::move(cmd), out, est);
    st.runtime_args = {"--threads", threads, "--batch", batch, "--progress", "log"};
    st.shards = true;
    return st;
  }
};

const nlohmann::json kHomesVersion = {{"home_generator", scenes::kHomeGeneratorVersion}};

/// Train homes, demonstrations and RL episodes.
void addDataStages(Plan& p) {
  const int homes = p.o.train_homes > 0 ? p.o.train_homes : p.quick ? 5 : 50;
  p.generator("train_homes", fmt::format("the {} train homes", homes), {},
              {"scenes", "generate", "--set", "train", "--count", std::to_string(homes), "--out", "train/homes"},
              "train/homes", p.ref.homes_per_home * homes)
      .settings = kHomesVersion;
  p.generator("demos_exploration", "the click expert's exploration in the train homes (FeudalNav's demonstrations)",
              {"train_homes"},
              {"demos", "generate", "--scenes", "train/homes", "--preset", p.quick ? "quick" : "paper", "--out", "train/demos_exploration"},
              "train/demos_exploration", p.ref.explore)
      .runtime_args = {"--threads", p.threads};
  p.generator("demos_shortest_path", "shortest-path walks of train-home episodes (BC's and NRNS's data)",
              {"train_homes"},
              {"demos", "generate", "--kind", "shortest-path", "--scenes", "train/homes", "--preset", p.tp,
               "--out", "train/demos_shortest_path"},
              "train/demos_shortest_path", p.ref.shortest_path)
      .runtime_args = {"--threads", p.threads};
  const fs::path dir = p.dir;
  Stage& rl = p.episodes("rl_episodes", "RL's image-goal episodes in the train homes that are not validation homes",
                         {"train_homes"}, "train/rl_homes", p.quick ? "quick" : "paper", "11", "train/rl_episodes",
                         p.ref.episodes);
  rl.settings = {{"homes", "all but every tenth"}};
  rl.before = [dir] { linkHomes(dir, "rl_homes", false); };
  Stage& val = p.episodes("val_episodes", "validation episodes in the held-out train homes (DD-PPO's learning curve)",
                          {"train_homes"}, "train/val_homes", p.quick ? "quick" : "medium", "0", "train/val_episodes",
                          p.ref.episodes);
  val.settings = {{"homes", "every tenth"}};
  val.before = [dir] { linkHomes(dir, "val_homes", true); };
}

/// Every learned agent, on the data stages' output.
void addTrainingStages(Plan& p) {
  const Reference& ref = p.ref;
  p.trainer("hlm", "FeudalNav's high-level manager: clusters, SMoG, isomap, imitator, the map's sigma",
            {"train_homes", "demos_exploration"}, {"train", "hlm", "--demos", "train/demos_exploration"}, "train/hlm",
            ref.hlm);
  p.trainer("feudalnav", "FeudalNav: WayNet H/RGBD-M (heatmap head), Cl worker, goal thresholds",
            {"train_homes", "demos_exploration", "hlm"},
            {"train", "feudalnav", "--demos", "train/demos_exploration", "--hlm", "train/hlm", "--waynet-head",
             "heatmap"},
            "models/feudalnav-cpu", ref.feudalnav);
  // Table 2's model: the agent's model plus the eight other WayNets on a
  // quarter of the decisions an epoch (as the shipped ablation was trained);
  // it starts from a copy of the agent's, so its own command always resumes.
  const fs::path dir = p.dir;
  p.trainer("feudalnav_table2", "Table 2's eight other WayNets beside the agent's (a quarter of the frames an epoch)",
            {"train_homes", "demos_exploration", "feudalnav"},
            {"train", "feudalnav", "--demos", "train/demos_exploration", "--hlm", "train/hlm", "--waynet-head",
             "heatmap", "--waynets", "all", "--frame-fraction", "0.25", "--resume"},
            "train/feudalnav-table2", ref.waynets)
      .before = [dir] {
    const fs::path to = dir / "train" / "feudalnav-table2";
    if (!fs::exists(to)) fs::copy(dir / "models" / "feudalnav-cpu", to, fs::copy_options::recursive);
  };
  for (const char* bc : {"bc_gru", "bc_metric_map"})
    p.trainer(bc, fmt::format("behaviour cloning, {} (the HLM's encoder, frozen)", bc),
              {"train_homes", "demos_shortest_path", "hlm"},
              {"train", bc, "--demos", "train/demos_shortest_path", "--encoder", "train/hlm"},
              fmt::format("models/{}-cpu", bc), std::string(bc) == "bc_gru" ? ref.bc_gru : ref.bc_metric_map);
  p.trainer("nrns", "NRNS: distance GCN, switch and goal heads", {"train_homes", "demos_shortest_path", "hlm"},
            {"train", "nrns", "--demos", "train/demos_shortest_path", "--encoder", "train/hlm"}, "models/nrns-cpu",
            ref.nrns);
  p.trainer("nrns_noise", "NRNS w/ noise: the graph built on noisy odometry (nrns-noise.yaml's sensor)",
            {"train_homes", "demos_shortest_path", "hlm"},
            {"train", "nrns", "--demos", "train/demos_shortest_path", "--encoder", "train/hlm", "--pose-noise-std",
             "0.01"},
            "train/nrns-noise", ref.nrns);
  const long long steps =
      p.o.ddppo_steps > 0 ? p.o.ddppo_steps : p.quick ? 20'000 : p.tp == "cpu" ? 10'000'000 : 100'000'000;
  p.trainer("ddppo", fmt::format("DD-PPO, {} steps in the train homes", steps),
            {"train_homes", "rl_episodes", "val_episodes"},
            {"train", "ddppo", "--episodes", "train/rl_episodes", "--val-episodes", "train/val_episodes",
             "--val-limit", p.quick ? "2" : "10", "--steps", std::to_string(steps), "--torch-threads", "1"},
            "models/ddppo-cpu", static_cast<double>(steps) / ref.ddppo_steps_per_s);
}

/// The test homes and episodes where reproduce looks for them, Tables 1 and
/// 2 on the models just trained, the report.
void addTestStages(Plan& p) {
  const RetrainOptions& o = p.o;
  const std::string t2 = retrainTable2Preset(o);
  p.generator("test_homes", "the 14 test homes", {}, {"scenes", "generate", "--set", "test", "--out", "data/scenes"},
              "data/scenes", 30)
      .settings = kHomesVersion;
  const auto test_episodes = [&](const std::string& name, const std::string& preset) {
    p.episodes(name, fmt::format("the {} preset's test episodes", preset), {"test_homes"}, "data/scenes", preset, "0",
               fmt::format("data/episodes/{}-s0-n14", preset), preset == "paper" ? 120.0 : 10.0);
  };
  test_episodes("test_episodes", o.preset);
  if (t2 != o.preset) test_episodes("test_episodes_table2", t2);

  std::string agent_list;
  for (const std::string& a : o.table1_agents) agent_list += (agent_list.empty() ? "" : ",") + a;
  p.evaluation("table1", fmt::format("Table 1: {} rows on the models just trained", o.table1_agents.size()),
               {"test_episodes", "feudalnav", "bc_gru", "bc_metric_map", "nrns", "ddppo"},
               {"reproduce", "--table", "1", "--agents", agent_list, "--models", "models"}, o.preset, "table1",
               evalSeconds(o, o.preset, o.table1_agents.size()));
  const std::string sim = NAVBENCH_SOURCE_DIR "/configs/sim/nrns-noise.yaml";
  const fs::path dir = p.dir;
  Stage& noise = p.evaluation("table1_nrns_noise", "Table 1's NRNS w/ noise: its noise model under nrns-noise.yaml",
                              {"test_episodes", "nrns_noise"},
                              {"reproduce", "--table", "1", "--agents", "nrns", "--models", "train/nrns-noise",
                               "--sim-config", "train/nrns-noise.yaml"},
                              o.preset, "table1-noise", evalSeconds(o, o.preset, 1));
  noise.settings = {{"sim_config_fnv1a", fileFnv1aHex(sim)}};
  noise.before = [dir, sim] {
    fs::copy_file(sim, dir / "train" / "nrns-noise.yaml", fs::copy_options::overwrite_existing);
  };
  p.evaluation("table2", fmt::format("Table 2: FeudalNav's 11 ablation rows on the {} episodes", t2),
               {t2 == o.preset ? "test_episodes" : "test_episodes_table2", "feudalnav_table2"},
               {"reproduce", "--table", "2", "--models", "train/feudalnav-table2"}, t2, "table2",
               evalSeconds(o, t2, 11));

  std::vector<std::string> report = {"report"};
  for (std::string row : o.table1_agents) {
    std::replace(row.begin(), row.end(), ':', '-');  // py:module:Class runs in a directory of that name
    report.push_back("table1/" + row);
  }
  report.insert(report.end(), {"table1-noise/nrns", "--out", "report", "--title", "navbench: the paper retrained"});
  p.generator("report", "the HTML report of Table 1's runs", {"table1", "table1_nrns_noise"}, report, "report", 5);
}

}  // namespace

std::string retrainPreset(const RetrainOptions& o) {
  if (!o.train_preset.empty()) return o.train_preset;
  return o.preset == "quick" ? "quick" : "cpu";
}

std::string retrainTable2Preset(const RetrainOptions& o) {
  if (!o.table2_preset.empty()) return o.table2_preset;
  return o.preset == "paper" ? "medium" : o.preset;
}

std::vector<Stage> retrainStages(const RetrainOptions& o) {
  const std::string tp = retrainPreset(o);
  if (tp != "quick" && tp != "cpu" && tp != "paper") fail("--train-preset must be quick, cpu or paper, got '{}'", tp);
  episodes::presetQuotas(o.preset);  // an unknown test preset fails here
  episodes::presetQuotas(retrainTable2Preset(o));
  Plan p{o, tp, reference(tp), fs::absolute(o.out), tp == "quick", std::to_string(o.threads), std::to_string(o.batch),
         {}};
  p.stages.reserve(32);  // the stages are returned by reference while they are added
  addDataStages(p);
  addTrainingStages(p);
  addTestStages(p);
  return std::move(p.stages);
}

}  // namespace navbench::app
