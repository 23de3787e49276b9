// `navbench train hlm`, `viz latent`, `viz mpm` and `bench hlm` on the quick
// demonstration set (fixture demos_quick), one home held out: every stage
// runs and writes what model.json promises, resume redoes nothing, the
// figures are real correlations, and bad files are named.
#include "support/RunCli.h"
#include "support/TestFiles.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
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

std::string setArgs() {
  return "--demos " + (kData / "quick").string() + " --scenes " + (kData / "homes").string();
}

fs::path tmpDir(const std::string& name) {
  return fs::temp_directory_path() / ("navbench_train_hlm_" + std::to_string(::getpid())) / name;
}

class TrainHlmCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = tmpDir("model");
    train_ = runCli("train hlm " + setArgs() + " --out " + model_.string() +
                    " --preset quick --baselines --hold-out-every 3 --threads 1");
  }
  static void TearDownTestSuite() { fs::remove_all(tmpDir("")); }
  void SetUp() override { ASSERT_EQ(train_.code, 0) << train_.output; }
  static fs::path model_;
  static navbench::testing::CliResult train_;
};
fs::path TrainHlmCli::model_;
navbench::testing::CliResult TrainHlmCli::train_;

TEST_F(TrainHlmCli, EveryStageRunsAndTheManifestSaysSo) {
  const nlohmann::json m = readJson(model_ / "model.json");
  EXPECT_EQ(m.at("kind"), "feudalnav_hlm");
  EXPECT_EQ(m.at("config").at("preset"), "quick");
  EXPECT_GT(m.at("config").at("mpm").at("pixels_per_unit").get<double>(), 0.0);
  ASSERT_EQ(m.at("data").at("held_out_homes").size(), 1u);  // train_002 of three homes
  EXPECT_EQ(m["data"]["held_out_homes"][0], "train_002.glb");
  EXPECT_LT(m["data"]["train_decisions"].get<int>(), m["data"]["decisions"].get<int>());
  for (const char* stage : {"smog", "moco", "features", "isomap", "imitator", "mpm_calibration"})
    EXPECT_TRUE(m.at("stages").contains(stage)) << stage;
  // The map's sigma is the sweep's best on the training trajectories.
  double best = -2.0, best_sigma = 0.0;
  for (const auto& point : m["stages"]["mpm_calibration"].at("sweep"))
    if (point.at("revisit_spearman").get<double>() > best) {
      best = point["revisit_spearman"];
      best_sigma = point["sigma_px"];
    }
  EXPECT_EQ(m["config"]["mpm"].at("sigma_px").get<double>(), best_sigma);
  EXPECT_GT(m["config"]["mpm"].at("saturation").get<double>(), 0.0);
  EXPECT_EQ(m["config"]["mpm"]["saturation"], m["stages"]["mpm_calibration"].at("saturation"));
  // SMoG learns: its loss falls from the first epoch to the second.
  const auto smog = m["stages"]["smog"]["loss_per_epoch"].get<std::vector<double>>();
  ASSERT_EQ(smog.size(), 2u);
  EXPECT_LT(smog[1], smog[0]);
  // The imitator reproduces the isomap on frames it did not fit.
  EXPECT_GT(m.at("imitator_r2").get<double>(), 0.5);
  EXPECT_TRUE(m.at("deviations_from_paper").contains("input"));
  const int n = m["data"]["decisions"];
  EXPECT_EQ(fs::file_size(model_ / "features.f32"), static_cast<uintmax_t>(n) * 128 * sizeof(float));
  EXPECT_EQ(fs::file_size(model_ / "isomap.f32"), static_cast<uintmax_t>(m["data"]["train_decisions"].get<int>()) * 2 * sizeof(float));
  for (const char* f : {"clusters.json", "smog/encoder.pt", "moco/encoder.pt", "imitator.pt"})
    EXPECT_TRUE(fs::exists(model_ / f)) << f;
  EXPECT_NE(train_.output.find("imitator R^2"), std::string::npos) << train_.output;
}

TEST_F(TrainHlmCli, ASecondRunNeedsResumeAndResumingRedoesNothing) {
  const auto refused = runCli("train hlm " + setArgs() + " --out " + model_.string() + " --preset quick --hold-out-every 3");
  EXPECT_NE(refused.code, 0);
  EXPECT_NE(refused.output.find("--resume"), std::string::npos) << refused.output;
  const std::string weights = fileBytes(model_ / "smog" / "encoder.pt");
  const auto again = runCli("train hlm " + setArgs() + " --out " + model_.string() +
                            " --preset quick --baselines --hold-out-every 3 --threads 1 --resume");
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_NE(again.output.find("smog: done already"), std::string::npos) << again.output;
  EXPECT_NE(again.output.find("clusters: using"), std::string::npos) << again.output;
  EXPECT_EQ(fileBytes(model_ / "smog" / "encoder.pt"), weights);
}

TEST_F(TrainHlmCli, VizLatentGivesASpearmanPerEncoderAndThePicture) {
  const fs::path out = tmpDir("latent");
  const auto r = runCli("viz latent " + setArgs() + " --models " + model_.string() + " --out " + out.string() +
                            " --threads 1 --json",
                        false);
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  for (const char* e : {"smog", "moco", "random_init"}) {
    ASSERT_TRUE(j.at("spearman").at(e).is_number()) << e;
    const double rho = j["spearman"][e];
    EXPECT_GE(rho, -1.0);
    EXPECT_LE(rho, 1.0);
  }
  EXPECT_GT(j.at("pairs").get<int>(), 1000);
  EXPECT_GT(fs::file_size(out / "latent_distances.png"), 1000u);
  EXPECT_EQ(readJson(out / "latent.json").at("pairs"), j["pairs"]);
}

TEST_F(TrainHlmCli, VizMpmGivesRevisitSpearmanOnHeldOutTrajectoriesOnly) {
  const fs::path out = tmpDir("mpm");
  const auto r = runCli("viz mpm " + setArgs() + " --models " + model_.string() + " --out " + out.string() +
                            " --threads 1 --json",
                        false);
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  const double rho = j.at("revisit_spearman");
  EXPECT_GE(rho, -1.0);
  EXPECT_LE(rho, 1.0);
  EXPECT_EQ(j.at("revisit_spearman_by_variant").at("H"), j["revisit_spearman"]);
  EXPECT_GT(j.at("steps").get<int>(), 50);
  EXPECT_TRUE(fs::exists(j.at("png").get<std::string>()));
  // Trajectory 0 was made in train_000, a training home.
  const auto bad = runCli("viz mpm " + setArgs() + " --models " + model_.string() + " --out " + out.string() +
                          " --trajectory 0");
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.output.find("not in a held-out home"), std::string::npos) << bad.output;
}

TEST_F(TrainHlmCli, BenchHlmPrintsTheStepAndMatchCosts) {
  const auto r = runCli("bench hlm --models " + model_.string() + " --steps 20 --threads 1 --json", false);
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_GT(j.at("ms_per_step").get<double>(), 0.0);
  EXPECT_NEAR(j["ms_per_step"].get<double>(),
              j["encode_ms"].get<double>() + j["imitator_ms"].get<double>() + j["mpm_update_and_crop_ms"].get<double>(), 1e-6);
  EXPECT_GT(j.at("match_ms").get<double>(), 0.0);
  EXPECT_GT(j.at("match").at("inliers").get<double>(), 50.0);
}

TEST(TrainHlmCliErrors, CorruptFilesAreNamed) {
  const fs::path out = tmpDir("corrupt");
  fs::create_directories(out);
  std::ofstream(out / "clusters.json") << "{ not json";
  const auto r = runCli("train hlm " + setArgs() + " --out " + out.string() + " --preset quick --hold-out-every 3");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find((out / "clusters.json").string()), std::string::npos) << r.output;
  std::ofstream(out / "model.json") << "[1, 2";
  const auto v = runCli("viz latent " + setArgs() + " --models " + out.string() + " --out " + out.string());
  EXPECT_NE(v.code, 0);
  EXPECT_NE(v.output.find((out / "model.json").string()), std::string::npos) << v.output;
  const auto p = runCli("train hlm " + setArgs() + " --out " + out.string() + " --preset fast");
  EXPECT_NE(p.code, 0);
  EXPECT_NE(p.output.find("unknown hlm preset 'fast'"), std::string::npos) << p.output;
  fs::remove_all(out);
}

}  // namespace
}  // namespace navbench
