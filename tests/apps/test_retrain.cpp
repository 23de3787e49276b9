// `navbench reproduce --retrain` on the quick presets, end to end: its plan,
// a kill -9 after a stage, the refusal to reuse the directory without
// --resume, the resume that finishes it without redoing finished stages,
// and what a changed input invalidates.
#include "support/RunCli.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <csignal>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <unistd.h>

namespace fs = std::filesystem;
using navbench::testing::runCli;

namespace {

std::string readFile(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

nlohmann::json readJson(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in, nullptr, false);
}

/// The plan's line for a stage: "run", "resume" or "done".
std::string planned(const std::string& plan, const std::string& stage) {
  std::istringstream in(plan);
  for (std::string line; std::getline(in, line);) {
    std::istringstream words(line);
    std::string index, name, what;
    words >> index >> name >> what;
    if (name == stage) return what;
  }
  return "missing";
}

const std::vector<std::string> kStages = {
    "train_homes", "demos_exploration", "demos_shortest_path", "rl_episodes", "val_episodes", "hlm", "feudalnav",
    "feudalnav_table2", "bc_gru", "bc_metric_map", "nrns", "nrns_noise", "ddppo", "test_homes", "test_episodes",
    "table1", "table1_nrns_noise", "table2", "report"};

TEST(Retrain, QuickPipelineEndToEndResumesAfterAKill) {
  const fs::path dir = fs::temp_directory_path() / ("navbench_retrain_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  // The quick presets, with BC's and NRNS's epochs, DD-PPO's steps and the
  // test episodes' actions cut to a smoke test's.
  const std::string base = "reproduce --retrain --preset quick --threads 2 --batch 2 --ddppo-steps 2048 --train-epochs 2 ";
  const std::string common = base + "--max-steps 60 ";
  const std::string args = common + "--limit 1 --out " + dir.string();

  // The plan names every stage and runs nothing.
  const auto plan = runCli(args + " --plan");
  ASSERT_EQ(plan.code, 0) << plan.output;
  EXPECT_NE(plan.output.find("19 stages, 19 to run"), std::string::npos) << plan.output;
  for (const std::string& s : kStages) EXPECT_EQ(planned(plan.output, s), "run") << s << "\n" << plan.output;
  EXPECT_FALSE(fs::exists(dir));

  // Start it, and kill -9 the pipeline once the shortest-path demos are done.
  const fs::path log = dir.string() + ".log";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    std::vector<std::string> words;
    std::istringstream in(args);
    for (std::string w; in >> w;) words.push_back(w);
    std::vector<char*> argv{const_cast<char*>(NAVBENCH_CLI)};
    for (std::string& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    ::execv(NAVBENCH_CLI, argv.data());
    ::_exit(127);
  }
  const fs::path marker = dir / "stages" / "demos_shortest_path.json";
  const auto t0 = std::chrono::steady_clock::now();
  while (true) {
    const nlohmann::json m = fs::exists(marker) ? readJson(marker) : nlohmann::json();
    if (m.is_object() && m.value("state", "") == "done") break;
    ASSERT_LT(std::chrono::steady_clock::now() - t0, std::chrono::minutes(5)) << readFile(log);
    int st = 0;
    ASSERT_EQ(::waitpid(pid, &st, WNOHANG), 0) << "the pipeline ended before the kill:\n" << readFile(log);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  // pid is the pipeline itself; its running stage dies with it.
  ::kill(pid, SIGKILL);
  int st = 0;
  ::waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFSIGNALED(st));

  const auto refused = runCli(args);
  EXPECT_NE(refused.code, 0);
  EXPECT_NE(refused.output.find("pass --resume"), std::string::npos) << refused.output;

  const auto resumed = runCli(args + " --resume");
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  EXPECT_EQ(planned(resumed.output, "demos_shortest_path"), "done") << resumed.output;
  EXPECT_NE(planned(resumed.output, "ddppo"), "done") << resumed.output;

  const nlohmann::json record = readJson(dir / "pipeline.json");
  ASSERT_TRUE(record.is_object());
  ASSERT_EQ(record["stages"].size(), kStages.size());
  double wall = 0;
  for (const auto& s : record["stages"]) {
    EXPECT_EQ(s["state"], "done") << s.dump();
    EXPECT_GT(s["wall_s"].get<double>(), 0.0) << s.dump();
    wall += s["wall_s"].get<double>();
  }
  EXPECT_NEAR(record["wall_s"].get<double>(), wall, 1e-6);
  for (const auto& s : record["stages"])  // the figures apps/RetrainStages.cpp's quick reference comes from
    std::printf("stage %-20s %7.1f s\n", s["name"].get<std::string>().c_str(), s["wall_s"].get<double>());
  EXPECT_EQ(record["sittings"].size(), 2u);  // the refused run wrote nothing
  EXPECT_TRUE(record["sittings"][0]["provenance"].contains("git_revision"));
  for (const char* before_kill : {"train_homes", "demos_exploration", "demos_shortest_path"})
    EXPECT_EQ(readJson(dir / "stages" / (std::string(before_kill) + ".json"))["attempts"], 1) << before_kill;
  // Inputs are recorded by key: Table 1's model of FeudalNav is the feudalnav stage's.
  const auto stage = [&](const std::string& name) {
    for (const auto& s : record["stages"])
      if (s["name"] == name) return s;
    return nlohmann::json();
  };
  EXPECT_EQ(stage("table1")["inputs"]["feudalnav"], stage("feudalnav")["key"]);

  // What it made: every model, Table 1 with the learned rows, Table 2's run
  // directories, the noise row and the report.
  for (const char* m : {"feudalnav-cpu", "bc_gru-cpu", "bc_metric_map-cpu", "nrns-cpu", "ddppo-cpu"})
    EXPECT_TRUE(fs::exists(dir / "models" / m / "model.json")) << m;
  const std::string table = readFile(dir / "table1" / "table.md");
  for (const char* row : {"feudalnav", "bc_gru", "nrns", "ddppo", "feudalnav+sling"})
    EXPECT_NE(table.find(row), std::string::npos) << row << "\n" << table;
  EXPECT_TRUE(fs::exists(dir / "table1-noise" / "nrns" / "episodes.jsonl"));
  for (const char* row : {"feudalnav-H-rgbd-m-cl", "feudalnav-none-rgb-det", "feudalnav-C-3rgbd-m-det"})
    EXPECT_TRUE(fs::exists(dir / "table2" / row / "episodes.jsonl")) << row;
  const std::string table2 = readFile(dir / "table2" / "table.md");
  EXPECT_NE(table2.find("RGBD-M"), std::string::npos) << table2;  // the module columns
  EXPECT_EQ(table2.find("(paper)"), std::string::npos) << table2;  // our rows only; the printed table adds the paper's
  EXPECT_TRUE(fs::exists(dir / "report" / "index.html"));
  // The records of Table 1's FeudalNav ran on the retrained model, not the shipped one.
  EXPECT_NE(readFile(dir / "table1" / "feudalnav" / "provenance.json").find(fs::absolute(dir / "models").string()),
            std::string::npos);

  // Up to date: nothing to run, on any number of threads. A changed input
  // invalidates what is downstream of it only.
  const auto again = runCli(args + " --resume --plan");
  EXPECT_NE(again.output.find("19 stages, 0 to run"), std::string::npos) << again.output;
  const auto one_thread = runCli(
      "reproduce --retrain --preset quick --threads 1 --batch 1 --ddppo-steps 2048 --train-epochs 2 --max-steps 60 "
      "--limit 1 --resume --plan --out " + dir.string());
  EXPECT_NE(one_thread.output.find("19 stages, 0 to run"), std::string::npos) << one_thread.output;
  const auto more_episodes = runCli(common + "--limit 2 --plan --out " + dir.string());
  const auto protocol_steps = runCli(base + "--max-steps 500 --limit 1 --plan --out " + dir.string());
  for (const std::string& s : kStages) {
    const bool eval = s == "table1" || s == "table1_nrns_noise" || s == "table2" || s == "report";
    EXPECT_EQ(planned(more_episodes.output, s), eval ? "redo" : "done") << s << "\n" << more_episodes.output;
    EXPECT_EQ(planned(protocol_steps.output, s), eval ? "redo" : "done") << s << "\n" << protocol_steps.output;
  }
  const auto more_homes = runCli(common + "--limit 1 --train-homes 6 --plan --out " + dir.string());
  for (const std::string& s : kStages) {
    const bool test_side = s == "test_homes" || s == "test_episodes";
    EXPECT_EQ(planned(more_homes.output, s), test_side ? "done" : "redo") << s << "\n" << more_homes.output;
  }
  fs::remove_all(dir);
  fs::remove(log);
}

TEST(Retrain, PaperPlanRunsTable2OnMediumUnlessAsked) {
  const auto paper = runCli("reproduce --retrain --plan --preset paper --out /nonexistent/x");
  ASSERT_EQ(paper.code, 0) << paper.output;
  EXPECT_NE(paper.output.find("20 stages, 20 to run"), std::string::npos) << paper.output;
  EXPECT_EQ(planned(paper.output, "test_episodes_table2"), "run") << paper.output;
  EXPECT_NE(paper.output.find("11 ablation rows on the medium episodes"), std::string::npos) << paper.output;
  EXPECT_NE(paper.output.find("DD-PPO, 10000000 steps"), std::string::npos) << paper.output;  // cpu training
  const auto all_paper = runCli("reproduce --retrain --plan --preset paper --table2-preset paper --out /nonexistent/x");
  EXPECT_NE(all_paper.output.find("19 stages, 19 to run"), std::string::npos) << all_paper.output;
  EXPECT_EQ(planned(all_paper.output, "test_episodes_table2"), "missing") << all_paper.output;
  const auto bad = runCli("reproduce --retrain --plan --preset paper --table2-preset huge --out /nonexistent/x");
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.output.find("huge"), std::string::npos) << bad.output;
}

TEST(Retrain, BadOptionsAreNamedErrors) {
  const auto tp = runCli("reproduce --retrain --plan --train-preset huge --out /nonexistent/x");
  EXPECT_NE(tp.code, 0);
  EXPECT_NE(tp.output.find("--train-preset must be quick, cpu or paper, got 'huge'"), std::string::npos) << tp.output;
  const auto table = runCli("reproduce --retrain --plan --table 2 --out /nonexistent/x");
  EXPECT_NE(table.code, 0);
  EXPECT_NE(table.output.find("--retrain makes its own models"), std::string::npos) << table.output;
  const auto seed = runCli("reproduce --retrain --plan --seed 3 --out /nonexistent/x");
  EXPECT_NE(seed.code, 0);
  EXPECT_NE(seed.output.find("--seed, --scene-count, --width"), std::string::npos) << seed.output;
  const auto steps = runCli("reproduce --retrain --plan --max-steps 0 --out /nonexistent/x");
  EXPECT_NE(steps.code, 0);
  EXPECT_NE(steps.output.find("--max-steps must be >= 1, got 0"), std::string::npos) << steps.output;
  const auto mpi = runCli("reproduce --retrain --mpi --out /nonexistent/x");
  EXPECT_NE(mpi.code, 0);
  EXPECT_NE(mpi.output.find("--launcher"), std::string::npos) << mpi.output;
}

}  // namespace
