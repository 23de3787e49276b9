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
// test, `paper` scaled from `cpu` by the presets' sizes (rough: never run).
struct Reference {
  double homes_per_home, explore, shortest_path, episodes, hlm, feudalnav, waynets, bc_gru, bc_metric_map, nrns;
  double ddppo_steps_per_s;
};
Reference reference(const std::string& train_preset) {
  if (train_preset == "quick") return {2, 20, 10, 5, 60, 60, 60, 20, 20, 60, 300};
  if (train_preset == "cpu") return {2, 120, 36, 30, 1800, 931, 1208, 541, 461, 877, 600};
  return {2, 120, 60, 30, 1800 * 60, 931 * 60, 1208 * 60, 541 * 20, 461 * 20, 877 * 20, 150};
}

/// Seconds an evaluation row takes here: 1.8 s a test episode (Table 1's
/// learned rows on `medium`, 600 episodes in about 1,100 s with 2 threads).
double evalSeconds(const RetrainOptions& o, size_t rows) {
  const int per_split = o.preset == "quick" ? 10 : o.preset == "medium" ? 100 : 968;
  const int n = o.limit > 0 ? std::min(o.limit, per_split) : per_split;
  return 1.8 * 6 * n * static_cast<double>(rows);
}

/// DIR/train/<name>: symbolic links to the homes of DIR/train/homes that are
/// (`held_out`) or are not validation homes: every tenth (train_009,
/// train_019, ...), or the last one of fewer than ten.
void linkHomes(const fs::path& dir, const std::string& name, bool held_out) {
  std::vector<std::string> homes;
  for (const auto& e : fs::directory_iterator(dir / "train" / "homes"))
    if (e.path().extension() == ".glb") homes.push_back(e.path().stem().string());
  std::sort(homes.begin(), homes.end());
  if (homes.size() < 2) fail("retrain: '{}' holds {} train homes; two or more are needed", (dir / "train/homes").string(), homes.size());
  const fs::path to = dir / "train" / name;
  fs::remove_all(to);
  fs::create_directories(to);
  for (size_t i = 0; i < homes.size(); ++i) {
    const bool val = homes.size() >= 10 ? i % 10 == 9 : i + 1 == homes.size();
    if (val != held_out) continue;
    for (const char* ext : {".glb", ".json"}) {
      const std::string file = homes[i] + ext;
      if (fs::exists(dir / "train" / "homes" / file))
        fs::create_symlink(fs::path("..") / "homes" / file, to / file);
    }
  }
}

}  // namespace

std::string retrainPreset(const RetrainOptions& o) {
  if (!o.train_preset.empty()) return o.train_preset;
  return o.preset == "quick" ? "quick" : "cpu";
}

std::vector<Stage> retrainStages(const RetrainOptions& o) {
  const std::string tp = retrainPreset(o);
  if (tp != "quick" && tp != "cpu" && tp != "paper") fail("--train-preset must be quick, cpu or paper, got '{}'", tp);
  episodes::presetQuotas(o.preset);  // an unknown test preset fails here
  const Reference ref = reference(tp);
  const fs::path dir = fs::absolute(o.out);
  const bool quick = tp == "quick";
  const int homes = o.train_homes > 0 ? o.train_homes : quick ? 5 : 50;
  const std::string threads = std::to_string(o.threads);
  const std::string batch = std::to_string(o.batch);
  const nlohmann::json homes_version = {{"home_generator", scenes::kHomeGeneratorVersion}};

  std::vector<Stage> s;
  // Commands run inside DIR, so every path below is relative to it and a
  // moved DIR keeps its keys.
  // A stage without resume_args is a generator: a killed one runs afresh.
  const auto add = [&](Stage st) {
    st.output = (dir / st.output).string();
    st.restart_when_killed = st.resume_args.empty();
    s.push_back(std::move(st));
  };
  const std::vector<std::string> train_common = {"--scenes", "train/homes", "--preset", tp, "--threads", threads};
  const auto trainer = [&](const std::string& name, const std::string& summary, std::vector<std::string> inputs,
                           std::vector<std::string> cmd, const std::string& out, double est) {
    cmd.insert(cmd.end(), train_common.begin(), train_common.end());
    cmd.insert(cmd.end(), {"--out", out});
    add({name, summary, std::move(inputs), std::move(cmd), {"--resume"}, {}, out, {}, est});
  };

  add({"train_homes", fmt::format("the {} train homes", homes), {},
       {"scenes", "generate", "--set", "train", "--count", std::to_string(homes), "--out", "train/homes"}, {},
       homes_version, "train/homes", {}, ref.homes_per_home * homes});
  add({"demos_exploration", "the click expert's exploration in the train homes (FeudalNav's demonstrations)",
       {"train_homes"},
       {"demos", "generate", "--scenes", "train/homes", "--preset", quick ? "quick" : "paper", "--threads", threads,
        "--out", "train/demos_exploration"},
       {}, {}, "train/demos_exploration", {}, ref.explore});
  add({"demos_shortest_path", "shortest-path walks of train-home episodes (BC's and NRNS's data)", {"train_homes"},
       {"demos", "generate", "--kind", "shortest-path", "--scenes", "train/homes", "--preset", tp, "--threads",
        threads, "--out", "train/demos_shortest_path"},
       {}, {}, "train/demos_shortest_path", {}, ref.shortest_path});
  Stage rl{"rl_episodes", "RL's image-goal episodes in the train homes that are not validation homes",
           {"train_homes"},
           {"episodes", "generate", "--scenes", "train/rl_homes", "--preset", quick ? "quick" : "paper", "--seed",
            "11", "--threads", threads, "--out", "train/rl_episodes"},
           {}, {{"homes", "all but every tenth"}}, "train/rl_episodes", [dir] { linkHomes(dir, "rl_homes", false); },
           ref.episodes};
  rl.shards = true;
  add(rl);
  Stage val{"val_episodes", "validation episodes in the held-out train homes (DD-PPO's learning curve)",
            {"train_homes"},
            {"episodes", "generate", "--scenes", "train/val_homes", "--preset", quick ? "quick" : "medium", "--seed",
             "0", "--threads", threads, "--out", "train/val_episodes"},
            {}, {{"homes", "every tenth"}}, "train/val_episodes", [dir] { linkHomes(dir, "val_homes", true); },
            ref.episodes};
  val.shards = true;
  add(val);
  trainer("hlm", "FeudalNav's high-level manager: clusters, SMoG, isomap, imitator, the map's sigma",
          {"train_homes", "demos_exploration"}, {"train", "hlm", "--demos", "train/demos_exploration"}, "train/hlm",
          ref.hlm);
  trainer("feudalnav", "FeudalNav: WayNet H/RGBD-M (heatmap head), Cl worker, goal thresholds",
          {"train_homes", "demos_exploration", "hlm"},
          {"train", "feudalnav", "--demos", "train/demos_exploration", "--hlm", "train/hlm", "--waynet-head", "heatmap"},
          "models/feudalnav-cpu", ref.feudalnav);
  {
    // Table 2's model: the agent's model plus the eight other WayNets on a
    // quarter of the decisions an epoch (as the shipped ablation was trained).
    Stage t2{"feudalnav_table2", "Table 2's eight other WayNets beside the agent's (a quarter of the frames an epoch)",
             {"train_homes", "demos_exploration", "feudalnav"},
             {"train", "feudalnav", "--demos", "train/demos_exploration", "--scenes", "train/homes", "--preset", tp,
              "--threads", threads, "--hlm", "train/hlm", "--waynet-head", "heatmap", "--waynets", "all",
              "--frame-fraction", "0.25", "--out", "train/feudalnav-table2", "--resume"},
             {"--resume"}, {}, "train/feudalnav-table2",
             [dir] {
               const fs::path to = dir / "train" / "feudalnav-table2";
               if (!fs::exists(to)) fs::copy(dir / "models" / "feudalnav-cpu", to, fs::copy_options::recursive);
             },
             ref.waynets};
    add(t2);
  }
  // --train-epochs caps the trainers that take --epochs (BC's and NRNS's).
  const auto epochs = [&](std::vector<std::string> cmd) {
    if (o.train_epochs > 0) cmd.insert(cmd.end(), {"--epochs", std::to_string(o.train_epochs)});
    return cmd;
  };
  for (const char* bc : {"bc_gru", "bc_metric_map"})
    trainer(bc, fmt::format("behaviour cloning, {} (the HLM's encoder, frozen)", bc),
            {"train_homes", "demos_shortest_path", "hlm"},
            epochs({"train", bc, "--demos", "train/demos_shortest_path", "--encoder", "train/hlm"}),
            fmt::format("models/{}-cpu", bc), std::string(bc) == "bc_gru" ? ref.bc_gru : ref.bc_metric_map);
  trainer("nrns", "NRNS: distance GCN, switch and goal heads", {"train_homes", "demos_shortest_path", "hlm"},
          epochs({"train", "nrns", "--demos", "train/demos_shortest_path", "--encoder", "train/hlm"}),
          "models/nrns-cpu", ref.nrns);
  trainer("nrns_noise", "NRNS w/ noise: the graph built on noisy odometry (nrns-noise.yaml's sensor)",
          {"train_homes", "demos_shortest_path", "hlm"},
          epochs({"train", "nrns", "--demos", "train/demos_shortest_path", "--encoder", "train/hlm",
                  "--pose-noise-std", "0.01"}),
          "train/nrns-noise", ref.nrns);
  {
    const long long steps = o.ddppo_steps > 0 ? o.ddppo_steps : quick ? 20'000 : tp == "cpu" ? 10'000'000 : 100'000'000;
    std::vector<std::string> cmd = {"train", "ddppo", "--episodes", "train/rl_episodes", "--val-episodes",
                                    "train/val_episodes", "--val-limit", quick ? "2" : "10", "--steps",
                                    std::to_string(steps), "--torch-threads", "1"};
    trainer("ddppo", fmt::format("DD-PPO, {} steps in the train homes", steps),
            {"train_homes", "rl_episodes", "val_episodes"}, cmd, "models/ddppo-cpu",
            static_cast<double>(steps) / ref.ddppo_steps_per_s);
  }

  // The test side: homes and episodes where reproduce looks for them.
  const std::string episodes_dir = fmt::format("data/episodes/{}-s0-n14", o.preset);
  add({"test_homes", "the 14 test homes", {}, {"scenes", "generate", "--set", "test", "--out", "data/scenes"}, {},
       homes_version, "data/scenes", {}, 30});
  Stage test_episodes{"test_episodes", fmt::format("the {} preset's test episodes", o.preset),
                      {"test_homes"},
                      {"episodes", "generate", "--scenes", "data/scenes", "--preset", o.preset, "--seed", "0",
                       "--threads", threads, "--out", episodes_dir},
                      {}, {}, episodes_dir, {}, o.preset == "paper" ? 120.0 : 10.0};
  test_episodes.shards = true;
  add(test_episodes);

  std::vector<std::string> eval_common = {"--preset", o.preset, "--data", "data", "--threads", threads, "--batch",
                                          batch, "--progress", "log"};
  if (o.limit > 0) eval_common.insert(eval_common.end(), {"--limit", std::to_string(o.limit)});
  const auto evaluation = [&](const std::string& name, const std::string& summary, std::vector<std::string> inputs,
                              std::vector<std::string> cmd, const std::string& out, double est,
                              nlohmann::json settings = nlohmann::json::object(), std::function<void()> before = {}) {
    cmd.insert(cmd.end(), eval_common.begin(), eval_common.end());
    cmd.insert(cmd.end(), {"--out", out});
    Stage st{name, summary, std::move(inputs), std::move(cmd), {"--resume"}, std::move(settings), out, std::move(before),
             est};
    st.shards = true;
    add(std::move(st));
  };
  std::vector<std::string> agents;
  for (const std::string& a : o.table1_agents) agents.push_back(a);
  std::string agent_list;
  for (const std::string& a : agents) agent_list += (agent_list.empty() ? "" : ",") + a;
  evaluation("table1", fmt::format("Table 1: {} rows on the models just trained", agents.size()),
             {"test_episodes", "feudalnav", "bc_gru", "bc_metric_map", "nrns", "ddppo"},
             {"reproduce", "--table", "1", "--agents", agent_list, "--models", "models"}, "table1",
             evalSeconds(o, agents.size()));
  {
    const std::string sim = NAVBENCH_SOURCE_DIR "/configs/sim/nrns-noise.yaml";
    evaluation("table1_nrns_noise", "Table 1's NRNS w/ noise: its noise model under nrns-noise.yaml",
               {"test_episodes", "nrns_noise"},
               {"reproduce", "--table", "1", "--agents", "nrns", "--models", "train/nrns-noise", "--sim-config",
                "train/nrns-noise.yaml"},
               "table1-noise", evalSeconds(o, 1), {{"sim_config_fnv1a", fileFnv1aHex(sim)}},
               [dir, sim] {
                 fs::copy_file(sim, dir / "train" / "nrns-noise.yaml", fs::copy_options::overwrite_existing);
               });
  }
  evaluation("table2", "Table 2: FeudalNav's 11 ablation rows", {"test_episodes", "feudalnav_table2"},
             {"reproduce", "--table", "2", "--models", "train/feudalnav-table2"}, "table2", evalSeconds(o, 11));
  {
    std::vector<std::string> cmd = {"report"};
    for (const std::string& a : agents) {
      std::string d = a;
      std::replace(d.begin(), d.end(), ':', '-');
      cmd.push_back("table1/" + d);
    }
    cmd.insert(cmd.end(), {"table1-noise/nrns", "--out", "report", "--title", "navbench: the paper retrained"});
    add({"report", "the HTML report of Table 1's runs", {"table1", "table1_nrns_noise"}, cmd, {}, {}, "report", {},
         5});
  }
  return s;
}

}  // namespace navbench::app
