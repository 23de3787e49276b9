// `navbench eval --mpi` under mpirun (Open MPI, one machine): the ranks share
// the episodes and rank 0 merges their logs, so -np 1, -np 2 and a run
// without MPI give the same records; a resumed run with another -np finishes
// an interrupted one, folding in what a dead rank had written, without
// redoing or duplicating an episode. Episode generation shared by ranks
// writes the files one process writes.
#include "eval/EvalTestData.h"
#include "support/RunCli.h"
#include "support/TestFiles.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

fs::path freshDir(const std::string& name) { return navbench::testing::freshTestDir("mpi_test", name); }

std::string evalArgs(const fs::path& out) {
  return fmt::format("eval --agent random --episodes '{}' --scenes '{}' --limit 3 --width 32 --height 24 --threads 1 "
                     "--progress quiet --out '{}'",
                     navbench::testing::evalEpisodesDir().string(), navbench::testing::kEvalScenes.string(), out.string());
}

/// `navbench ARGS --mpi` on `ranks` processes; stdout and stderr.
navbench::testing::CliResult mpirun(int ranks, const std::string& args) {
  const std::string cmd = fmt::format("timeout 300 mpirun --oversubscribe --allow-run-as-root --bind-to none -np {} {} {} --mpi 2>&1",
                                      ranks, NAVBENCH_CLI, args);
  navbench::testing::CliResult r;
  FILE* p = popen(cmd.c_str(), "r");
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, p)) r.output.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

bool haveMpi() {
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0) return false;
  const auto r = mpirun(1, "eval --help");
  return r.output.find("built without MPI") == std::string::npos;
}

std::vector<std::string> lines(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) out.push_back(l);
  return out;
}

/// The records without their wall times, sorted: what must not depend on ranks.
std::multiset<std::string> records(const fs::path& run) {
  std::multiset<std::string> out;
  for (const std::string& l : lines(run / "episodes.jsonl")) {
    nlohmann::json j = nlohmann::json::parse(l);
    j.erase("wall_seconds");
    out.insert(j.dump());
  }
  return out;
}

TEST(Mpi, OneRankTwoRanksAndNoMpiGiveTheSameRecords) {
  if (!haveMpi()) GTEST_SKIP() << "mpirun or MPI support missing (scripts/install-deps.sh installs openmpi)";
  const fs::path plain = freshDir("plain"), one = freshDir("one"), two = freshDir("two");
  const auto r = navbench::testing::runCli(evalArgs(plain));
  ASSERT_EQ(r.code, 0) << r.output;
  const auto want = records(plain);
  ASSERT_EQ(want.size(), 18u);
  for (const auto& [ranks, dir] : {std::pair{1, one}, std::pair{2, two}}) {
    const auto m = mpirun(ranks, evalArgs(dir));
    ASSERT_EQ(m.code, 0) << m.output;
    EXPECT_EQ(records(dir), want) << ranks << " ranks";
    EXPECT_FALSE(fs::exists(dir / "ranks")) << "rank logs are merged and removed";
    EXPECT_EQ(lines(dir / "episodes.jsonl").size(), 18u);
    // The session's figures are every rank's, with each rank's listed.
    std::ifstream in(dir / "provenance.json");
    const nlohmann::json prov = nlohmann::json::parse(in);
    EXPECT_EQ(prov.at("episodes_run").get<int>(), 18) << ranks << " ranks";
    ASSERT_EQ(prov.at("per_rank").size(), static_cast<size_t>(ranks));
    long long steps = 0;
    int episodes = 0;
    for (const auto& r : prov.at("per_rank")) {
      episodes += r.at("episodes_run").get<int>();
      steps += r.at("steps_run").get<long long>();
      EXPECT_LE(r.at("wall_seconds").get<double>(), prov.at("wall_seconds").get<double>());
    }
    EXPECT_EQ(episodes, 18);
    EXPECT_EQ(steps, prov.at("steps_run").get<long long>());
    if (ranks == 2) {  // round-robin over 18: 9 each
      EXPECT_EQ(prov["per_rank"][0].at("episodes_run").get<int>(), 9);
      EXPECT_EQ(prov["per_rank"][1].at("episodes_run").get<int>(), 9);
    }
  }
  EXPECT_EQ(navbench::testing::fileBytes(two / "table.md"), navbench::testing::fileBytes(plain / "table.md"));
}

TEST(Mpi, ActuationNoiseGivesTheSameRecordsOnAnyNumberOfRanks) {
  // The noise is seeded per episode: which rank runs an episode changes nothing.
  if (!haveMpi()) GTEST_SKIP() << "mpirun or MPI support missing (scripts/install-deps.sh installs openmpi)";
  const fs::path plain = freshDir("noisy_plain"), two = freshDir("noisy_two"), ideal = freshDir("noisy_ideal");
  const std::string noise = fmt::format(" --sim-config '{}/configs/sim/locobot-habitat.yaml'", NAVBENCH_SOURCE_DIR);
  const auto r = navbench::testing::runCli(evalArgs(plain) + noise);
  ASSERT_EQ(r.code, 0) << r.output;
  const auto m = mpirun(2, evalArgs(two) + noise);
  ASSERT_EQ(m.code, 0) << m.output;
  EXPECT_EQ(records(two), records(plain));
  ASSERT_EQ(navbench::testing::runCli(evalArgs(ideal)).code, 0);
  EXPECT_NE(records(ideal), records(plain));  // the noise acts
}

TEST(Mpi, AResumeWithOtherRanksFinishesAnInterruptedRunAndKeepsADeadRanksRecords) {
  if (!haveMpi()) GTEST_SKIP() << "mpirun or MPI support missing (scripts/install-deps.sh installs openmpi)";
  const fs::path plain = freshDir("plain2"), run = freshDir("interrupted");
  ASSERT_EQ(navbench::testing::runCli(evalArgs(plain)).code, 0);
  const auto want = records(plain);
  const auto all = lines(plain / "episodes.jsonl");
  // An interrupted 2-rank run: 7 records merged, 3 more in rank 1's log
  // (it died before the merge), one of them cut off mid-line.
  const auto m = mpirun(2, evalArgs(run));
  ASSERT_EQ(m.code, 0) << m.output;
  {
    std::ofstream log(run / "episodes.jsonl", std::ios::trunc);
    for (size_t i = 0; i < 7; ++i) log << all[i] << "\n";
    fs::create_directories(run / "ranks");
    std::ofstream dead(run / "ranks" / "rank-1.jsonl");
    for (size_t i = 7; i < 10; ++i) dead << all[i] << "\n";
    dead << all[10].substr(0, all[10].size() / 2);  // the write a kill cut short
  }
  const auto resumed = mpirun(3, evalArgs(run) + " --resume");
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("3 records of an earlier run's ranks merged"), std::string::npos) << resumed.output;
  EXPECT_EQ(records(run), want);
  EXPECT_EQ(lines(run / "episodes.jsonl").size(), 18u);  // nothing twice
  // Without MPI too: a leftover rank log is folded in, and nothing is rerun.
  const fs::path again = freshDir("again");
  fs::copy(run, again, fs::copy_options::recursive);
  fs::create_directories(again / "ranks");
  {
    std::ofstream extra(again / "ranks" / "rank-0.jsonl");
    extra << all[0] << "\n";  // already merged: skipped
  }
  const auto plain_resume = navbench::testing::runCli(evalArgs(again) + " --resume");
  ASSERT_EQ(plain_resume.code, 0) << plain_resume.output;
  EXPECT_EQ(records(again), want);
  EXPECT_FALSE(fs::exists(again / "ranks"));
}

/// Every file of a dataset directory, by relative path, with its bytes.
std::map<std::string, std::string> datasetFiles(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).string()] = navbench::testing::fileBytes(e.path());
  return out;
}

TEST(Mpi, EpisodeGenerationSharedByRanksWritesTheSameDataset) {
  if (!haveMpi()) GTEST_SKIP() << "mpirun or MPI support missing (scripts/install-deps.sh installs openmpi)";
  const auto args = [](const fs::path& out) {
    return fmt::format("episodes generate --scenes '{}' --preset quick --seed 5 --threads 1 --out '{}'",
                       navbench::testing::kEvalScenes.string(), out.string());
  };
  const fs::path plain = freshDir("gen_plain");
  const auto r = navbench::testing::runCli(args(plain));
  ASSERT_EQ(r.code, 0) << r.output;
  const auto want = datasetFiles(plain);
  ASSERT_GE(want.size(), 7u);  // six split files and generation.json
  for (int ranks : {2, 3}) {
    const fs::path dir = freshDir(fmt::format("gen_np{}", ranks));
    const auto m = mpirun(ranks, args(dir));
    ASSERT_EQ(m.code, 0) << m.output;
    EXPECT_NE(m.output.find(fmt::format("rank 1/{}: scene", ranks)), std::string::npos) << "rank 1 loads its own homes";
    const auto got = datasetFiles(dir);
    EXPECT_EQ(got.size(), want.size()) << ranks << " ranks";
    for (const auto& [name, bytes] : want) EXPECT_TRUE(got.count(name) && got.at(name) == bytes) << name << ", " << ranks << " ranks";
  }
}

TEST(Mpi, ReproduceSharedByRanksGeneratesTheSameDataAndTable) {
  if (!haveMpi()) GTEST_SKIP() << "mpirun or MPI support missing (scripts/install-deps.sh installs openmpi)";
  const auto args = [](const fs::path& out) {
    return fmt::format("reproduce --out '{}' --scene-count 2 --agents random --limit 2 --width 32 --height 24 "
                       "--threads 1 --progress quiet", out.string());
  };
  const fs::path plain = freshDir("rep_plain"), two = freshDir("rep_np2");
  const auto r = navbench::testing::runCli(args(plain));
  ASSERT_EQ(r.code, 0) << r.output;
  const auto m = mpirun(2, args(two));
  ASSERT_EQ(m.code, 0) << m.output;
  const auto want = datasetFiles(plain / "data" / "episodes"), got = datasetFiles(two / "data" / "episodes");
  EXPECT_EQ(got.size(), want.size());
  for (const auto& [name, bytes] : want) EXPECT_TRUE(got.count(name) && got.at(name) == bytes) << name;
  EXPECT_EQ(navbench::testing::fileBytes(two / "table.md"), navbench::testing::fileBytes(plain / "table.md"));
}

TEST(Mpi, AnErrorOnOneRankEndsEveryRank) {
  if (!haveMpi()) GTEST_SKIP() << "mpirun or MPI support missing (scripts/install-deps.sh installs openmpi)";
  const fs::path run = freshDir("taken");
  ASSERT_EQ(navbench::testing::runCli(evalArgs(run)).code, 0);
  // Rank 0 refuses a directory that holds results; the other rank, waiting at
  // the barrier for it, must not be left hanging.
  const auto m = mpirun(2, evalArgs(run));
  EXPECT_NE(m.code, 0);
  EXPECT_NE(m.code, 124) << "timed out: a rank hung";
  EXPECT_NE(m.output.find("already holds results"), std::string::npos) << m.output;
}

}  // namespace
