// The retrain pipeline's runner (apps/StagePipeline.h) on shell stages: what
// runs, what is skipped, what a changed input invalidates, how a killed
// stage continues, and the errors it gives.
#include "apps/StagePipeline.h"

#include "core/Error.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace fs = std::filesystem;
using navbench::app::PipelineOptions;
using navbench::app::runPipeline;
using navbench::app::Stage;
using navbench::app::stageKeys;

namespace {

class StagePipelineTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("navbench_stage_pipeline_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// A stage running `script` in sh inside the pipeline's directory; it
  /// writes `out/` and appends its name to runs.txt.
  Stage shell(const std::string& name, const std::string& script, std::vector<std::string> inputs = {}) {
    Stage s;
    s.name = name;
    s.summary = "test stage " + name;
    s.inputs = std::move(inputs);
    s.command = {"-c", "mkdir -p " + name + " && echo " + name + " >> runs.txt && " + script, name};
    s.output = (dir_ / name).string();
    s.estimate_s = 1;
    return s;
  }
  PipelineOptions options() const {
    PipelineOptions o;
    o.dir = dir_.string();
    o.program = "/bin/sh";
    o.label = "test";
    return o;
  }
  std::string runs() const { return read(dir_ / "runs.txt"); }
  static std::string read(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  nlohmann::json manifest(const std::string& name) const {
    std::ifstream in(dir_ / "stages" / (name + ".json"));
    return nlohmann::json::parse(in);
  }

  fs::path dir_;
};

TEST_F(StagePipelineTest, KeysChangeDownstreamOfAChangedInputOnly) {
  std::vector<Stage> stages = {shell("a", "true"), shell("b", "true", {"a"}), shell("c", "true"),
                               shell("d", "true", {"b", "c"})};
  const auto before = stageKeys(stages);
  stages[0].settings["generator_version"] = 2;
  const auto after = stageKeys(stages);
  EXPECT_NE(before[0], after[0]);
  EXPECT_NE(before[1], after[1]);  // reads a
  EXPECT_EQ(before[2], after[2]);  // does not
  EXPECT_NE(before[3], after[3]);  // reads b
  stages[2].command.push_back("--preset=cpu");
  const auto again = stageKeys(stages);
  EXPECT_EQ(after[0], again[0]);
  EXPECT_EQ(after[1], again[1]);
  EXPECT_NE(after[2], again[2]);
  EXPECT_NE(after[3], again[3]);
}

TEST_F(StagePipelineTest, RunsOnceThenSkipsAndRerunsWhatAChangeInvalidates) {
  std::vector<Stage> stages = {shell("a", "echo 1 > a/x"), shell("b", "cat a/x > b/y", {"a"}), shell("c", "true")};
  runPipeline(stages, options());
  EXPECT_EQ(runs(), "a\nb\nc\n");
  EXPECT_EQ(read(dir_ / "b" / "y"), "1\n");
  runPipeline(stages, options());
  EXPECT_EQ(runs(), "a\nb\nc\n");  // all up to date

  fs::create_directories(dir_ / "a");
  std::ofstream(dir_ / "a" / "stale") << "left by the old a";
  stages[0].command[1] = "mkdir -p a && echo a >> runs.txt && echo 2 > a/x";
  runPipeline(stages, options());
  EXPECT_EQ(runs(), "a\nb\nc\na\nb\n");
  EXPECT_EQ(read(dir_ / "b" / "y"), "2\n");
  EXPECT_FALSE(fs::exists(dir_ / "a" / "stale"));  // a changed stage starts from an empty output

  std::ifstream in(dir_ / "pipeline.json");
  const nlohmann::json record = nlohmann::json::parse(in);
  ASSERT_EQ(record["stages"].size(), 3u);
  EXPECT_EQ(record["stages"][1]["name"], "b");
  EXPECT_EQ(record["stages"][1]["state"], "done");
  EXPECT_EQ(record["stages"][1]["inputs"]["a"], record["stages"][0]["key"]);
  EXPECT_EQ(record["stages"][1]["attempts"], 1);  // the rerun was a new key's first attempt
  EXPECT_EQ(record["sittings"].size(), 3u);
}

TEST_F(StagePipelineTest, AKilledStageContinuesWithItsResumeArgumentsAndKeepsItsOutput) {
  // The first attempt leaves partial work and dies; the second is told to resume.
  Stage s = shell("train", "if [ \"$1\" = --resume ]; then touch train/done; else touch train/epoch1; exit 9; fi");
  s.resume_args = {"--resume"};
  std::vector<Stage> stages = {shell("data", "true"), s};
  try {
    runPipeline(stages, options());
    FAIL() << "a failing stage passed";
  } catch (const navbench::Error& e) {
    EXPECT_NE(std::string(e.what()).find("stage train failed (exit 9)"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("train.log"), std::string::npos) << e.what();
  }
  EXPECT_EQ(manifest("train")["state"], "running");
  runPipeline(stages, options());
  EXPECT_EQ(runs(), "data\ntrain\ntrain\n");
  EXPECT_TRUE(fs::exists(dir_ / "train" / "epoch1"));
  EXPECT_TRUE(fs::exists(dir_ / "train" / "done"));
  EXPECT_EQ(manifest("train")["state"], "done");
  EXPECT_EQ(manifest("train")["attempts"], 2);
  EXPECT_EQ(manifest("data")["attempts"], 1);
}

TEST_F(StagePipelineTest, AKilledGeneratorRunsAfresh) {
  Stage s = shell("gen", "if [ -e gen/partial ]; then exit 0; fi; touch gen/partial; exit 1");
  s.restart_when_killed = true;
  EXPECT_THROW(runPipeline({s}, options()), navbench::Error);
  EXPECT_TRUE(fs::exists(dir_ / "gen" / "partial"));
  EXPECT_THROW(runPipeline({s}, options()), navbench::Error);  // its partial output was removed, so it failed again
}

TEST_F(StagePipelineTest, BadPipelinesAreNamedErrors) {
  auto expectError = [&](const std::vector<Stage>& stages, const std::string& part) {
    try {
      runPipeline(stages, options());
      FAIL() << "accepted; expected an error with '" << part << "'";
    } catch (const navbench::Error& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  expectError({shell("b", "true", {"a"}), shell("a", "true")}, "stage 'b' reads 'a', which is not an earlier stage");
  expectError({shell("a", "true"), shell("a", "true")}, "stage 'a' is listed twice");
  Stage outside = shell("x", "true");
  outside.output = (dir_.parent_path() / "elsewhere").string();
  expectError({outside}, "which is not inside");
  Stage whole = shell("y", "true");
  whole.output = dir_.string();
  expectError({whole}, "which is not inside");
  fs::create_directories(dir_ / "stages");
  std::ofstream(dir_ / "stages" / "a.json") << "{ not json";
  expectError({shell("a", "true")}, "a.json' is not a stage manifest");
  EXPECT_FALSE(fs::exists(dir_ / "runs.txt"));  // nothing ran
}

TEST_F(StagePipelineTest, ASecondPipelineInTheSameDirectoryIsRefused) {
  Stage s = shell("a", "true");
  const PipelineOptions o = options();
  s.before = [&] {
    try {
      runPipeline({shell("b", "true")}, o);
      ADD_FAILURE() << "a second pipeline ran in a directory in use";
    } catch (const navbench::Error& e) {
      EXPECT_NE(std::string(e.what()).find("in use by another pipeline"), std::string::npos) << e.what();
    }
  };
  runPipeline({s}, o);
  EXPECT_EQ(runs(), "a\n");
}

TEST_F(StagePipelineTest, ShardingStagesRunUnderTheLauncherWithMpiAndKeepTheirKeys) {
  // The launcher here is env, which sets a variable and runs the rest.
  Stage shard = shell("eval", "echo \"$LAUNCHED $1\" > eval/how");
  shard.shards = true;
  Stage train = shell("train", "echo \"${LAUNCHED:-plain} $1\" > train/how");
  PipelineOptions o = options();
  o.launcher = {"env", "LAUNCHED=yes"};
  const auto keys = stageKeys({train, shard});
  runPipeline({train, shard}, o);
  EXPECT_EQ(read(dir_ / "eval" / "how"), "yes --mpi\n");
  EXPECT_EQ(read(dir_ / "train" / "how"), "plain \n");
  // Without a launcher the same stages are up to date: ranks do not change results.
  EXPECT_EQ(manifest("eval")["key"], keys[1]);
  runPipeline({train, shard}, options());
  EXPECT_EQ(runs(), "train\neval\n");
}

TEST_F(StagePipelineTest, RuntimeArgumentsArePassedButNotHashed) {
  Stage s = shell("eval", "echo \"$1 $2\" > eval/threads");
  s.runtime_args = {"--threads", "2"};
  const auto key = stageKeys({s});
  runPipeline({s}, options());
  EXPECT_EQ(read(dir_ / "eval" / "threads"), "--threads 2\n");
  s.runtime_args = {"--threads", "16"};  // a bigger machine: same key, nothing to redo
  EXPECT_EQ(stageKeys({s}), key);
  runPipeline({s}, options());
  EXPECT_EQ(runs(), "eval\n");
}

TEST_F(StagePipelineTest, ThePlanRunsNothing) {
  PipelineOptions o = options();
  o.plan_only = true;
  runPipeline({shell("a", "true")}, o);
  EXPECT_FALSE(fs::exists(dir_ / "runs.txt"));
  EXPECT_FALSE(fs::exists(dir_ / "stages"));
}

}  // namespace
