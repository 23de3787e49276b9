// `navbench train nrns` on the quick shortest-path set (fixture demos_quick)
// end to end: the model trains, resumes without retraining and refuses to be
// overwritten; the agent it makes evaluates on episodes of those homes,
// and a rerun gives identical records, with the simulator's noise on as
// well; bad agent options and negative training noise are named errors.
#include "support/RunCli.h"
#include "support/TestFiles.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

#include <unistd.h>

namespace navbench {
namespace {

namespace fs = std::filesystem;
using navbench::testing::fileBytes;
using navbench::testing::readJson;
using navbench::testing::runCli;

const fs::path kData = NAVBENCH_DEMOS_DATA;
const std::string kSource = NAVBENCH_SOURCE_DIR;

fs::path tmpDir() { return fs::temp_directory_path() / ("navbench_train_nrns_" + std::to_string(::getpid())); }

std::string trainArgs(const fs::path& out) {
  return "train nrns --demos " + (kData / "shortest").string() + " --scenes " + (kData / "homes").string() +
         " --encoder " + kSource + "/models/feudalnav-cpu/hlm --preset quick --threads 2 --out " + out.string();
}

/// One quick model for every test of this file, trained once.
const fs::path& model() {
  static const fs::path out = [] {
    const fs::path dir = tmpDir() / "model";
    fs::remove_all(dir);
    const auto r = runCli(trainArgs(dir));
    EXPECT_EQ(r.code, 0) << r.output;
    return dir;
  }();
  return out;
}

const fs::path& episodes() {
  static const fs::path out = [] {
    const fs::path dir = tmpDir() / "episodes";
    fs::remove_all(dir);
    const auto r = runCli("episodes generate --scenes " + (kData / "homes").string() + " --preset quick --out " +
                          dir.string());
    EXPECT_EQ(r.code, 0) << r.output;
    return dir;
  }();
  return out;
}

fs::path options(const std::string& name, const std::string& extra = "") {
  const fs::path json = model() / "model.json", cfg = tmpDir() / (name + ".yaml");
  std::ofstream(cfg) << "model: " << json.string() << "\n" << extra;
  return cfg;
}

testing::CliResult evalNrns(const std::string& agent, const fs::path& cfg, const fs::path& out,
                            const std::string& extra = "") {
  fs::remove_all(out);
  return runCli("eval --agent " + agent + " --agent-config " + cfg.string() + " --episodes " + episodes().string() +
                " --scenes " + (kData / "homes").string() + " --limit 1 --threads 2 --width 160 --height 120 --out " +
                out.string() + " --progress quiet " + extra);
}

TEST(NrnsTraining, TrainsResumesWithoutRetrainingAndRefusesToOverwrite) {
  const nlohmann::json m = readJson(model() / "model.json");
  EXPECT_EQ(m.at("kind"), "nrns");
  EXPECT_GT(m.at("data").at("graphs").get<size_t>(), 0u);
  EXPECT_GT(m.at("data").at("pairs").get<size_t>(), 0u);
  EXPECT_EQ(m.at("history").size(), 2u);
  EXPECT_TRUE(m.at("encoder").at("frozen").get<bool>());
  EXPECT_FALSE(m.at("deviations_from_paper").at("method").empty());
  // The losses of a handful of walks fall.
  EXPECT_LT(m.at("history")[1].at("loss").get<double>(), m.at("history")[0].at("loss").get<double>());
  const std::string weights = fileBytes(model() / "nets.pt");
  const auto again = runCli(trainArgs(model()) + " --resume");
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_EQ(fileBytes(model() / "nets.pt"), weights);
  EXPECT_EQ(readJson(model() / "model.json").at("resumed_from_epoch").get<int>(), 2);
  const auto clash = runCli(trainArgs(model()));
  EXPECT_NE(clash.code, 0);
  EXPECT_NE(clash.output.find("--resume"), std::string::npos) << clash.output;
}

TEST(NrnsTraining, TheAgentEvaluatesAndARerunGivesIdenticalRecordsWithAndWithoutNoise) {
  const fs::path cfg = options("plain");
  for (const std::string& sim : {std::string(), " --sim-config " + kSource + "/configs/sim/nrns-noise.yaml"}) {
    const fs::path a = tmpDir() / "run_a", b = tmpDir() / "run_b";
    const auto ra = evalNrns("nrns", cfg, a, sim);
    ASSERT_EQ(ra.code, 0) << ra.output;
    const auto rb = evalNrns("nrns", cfg, b, sim + " --batch 2");
    ASSERT_EQ(rb.code, 0) << rb.output;
    const auto ea = testing::episodeRecords(a / "episodes.jsonl"), eb = testing::episodeRecords(b / "episodes.jsonl");
    ASSERT_EQ(ea.size(), 6u) << sim;
    EXPECT_EQ(ea, eb) << sim;
    // NRNS reads odometry: its run says so.
    EXPECT_NE(fileBytes(a / "config.yaml").find("uses_pose: true"), std::string::npos);
  }
}

TEST(NrnsTraining, TheNavmeshVariantIsPrivilegedAndRuns) {
  const fs::path out = tmpDir() / "navmesh";
  const auto r = evalNrns("nrns+navmesh", options("navmesh"), out);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(fileBytes(out / "config.yaml").find("privileged: true"), std::string::npos);
}

TEST(NrnsTraining, BadOptionsAreNamedErrors) {
  const auto unknown = evalNrns("nrns", options("unknown", "ghost_validity: oracle\n"), tmpDir() / "bad1");
  EXPECT_NE(unknown.code, 0);
  EXPECT_NE(unknown.output.find("ghost_validity"), std::string::npos) << unknown.output;
  EXPECT_NE(unknown.output.find("oracle"), std::string::npos) << unknown.output;
  // The navmesh check reads ground truth: never on the unprivileged row.
  const auto leak = evalNrns("nrns", options("leak", "ghost_validity: navmesh\n"), tmpDir() / "bad2");
  EXPECT_NE(leak.code, 0);
  EXPECT_NE(leak.output.find("nrns+navmesh"), std::string::npos) << leak.output;
  // Negative odometry noise for the w/ noise model.
  const auto negative = runCli(trainArgs(tmpDir() / "negative") + " --pose-noise-std -0.01");
  EXPECT_NE(negative.code, 0);
  EXPECT_NE(negative.output.find("--pose-noise-std"), std::string::npos) << negative.output;
  const auto pairs = runCli(trainArgs(tmpDir() / "pairs") + " --pairs everywhere");
  EXPECT_NE(pairs.code, 0);
  EXPECT_NE(pairs.output.find("everywhere"), std::string::npos) << pairs.output;
  // A model whose networks changed since training.
  const fs::path dir = tmpDir() / "tampered";
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(model() / "model.json", dir / "model.json");
  std::ofstream(dir / "nets.pt") << "not weights";
  const fs::path cfg = tmpDir() / "tampered.yaml";
  std::ofstream(cfg) << "model: " << (dir / "model.json").string() << "\n";
  const auto tampered = evalNrns("nrns", cfg, tmpDir() / "bad3");
  EXPECT_NE(tampered.code, 0);
  EXPECT_NE(tampered.output.find("nets.pt"), std::string::npos) << tampered.output;
}

}  // namespace
}  // namespace navbench
