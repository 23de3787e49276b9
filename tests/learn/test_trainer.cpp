// Training on the quick demonstration set: the click network learns (its
// loss ends well below always answering the mean click), a run interrupted
// in-process or killed with SIGKILL resumes from its last checkpoint to the
// same losses as an uninterrupted run, and bad resumes are named.
#include "core/Error.h"
#include "core/Hash.h"
#include "agents/feudalnav/train/ClickTraining.h"
#include "learn/Trainer.h"
#include "scenes/MeshLoader.h"
#include "support/RunCli.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace navbench::learn {
namespace {

namespace fs = std::filesystem;
using navbench::testing::runCli;
using namespace navbench::feudalnav;  // the click network is the Trainer's test model

const fs::path kData = NAVBENCH_DEMOS_DATA;

fs::path tmp(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("navbench_trainer_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p.parent_path());
  return p;
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const demos::DemoFrames& quickSet() {
  static const demos::DemoFrames data = [] {
    std::map<std::string, demos::FrameScene> scenes;
    for (const char* id : {"train_000.glb", "train_001.glb", "train_002.glb"}) {
      const fs::path f = kData / "homes" / id;
      scenes[id] = {fmt::format("{:016x}", fnv1a(readFile(f))),
                    std::make_shared<const sim::Scene>(scenes::loadScene(f.string()))};
    }
    return demos::DemoFrames(demos::DemoFrames::readSet((kData / "quick").string()), scenes);
  }();
  return data;
}

ClickTrainRequest request(const fs::path& out, int epochs) {
  ClickTrainRequest r;
  r.demos_dir = (kData / "quick").string();
  r.out = out.string();
  r.preset = clickNetPreset("quick");
  r.preset.epochs = epochs;
  r.threads = 1;  // ctest runs tests side by side: one torch thread each avoids oversubscription
  return r;
}

TEST(ClickNet, QuickPresetLearnsTheClickWellBelowTheMeanClick) {
  const fs::path out = tmp("learns");
  const ClickTrainResult r = trainClickNet(quickSet(), request(out, clickNetPreset("quick").epochs));
  ASSERT_EQ(r.losses.size(), 30u);
  EXPECT_GT(r.baseline, 0.01);  // clicks do spread: the task is not trivial
  // Libtorch's kernels differ by CPU (AVX2 or AVX-512 paths), and so does
  // the last epoch: under 0.6 of the mean click on one 2-core VM, 0.61 on another.
  EXPECT_LT(r.losses.back(), 0.7 * r.baseline) << "final " << r.losses.back() << " baseline " << r.baseline;
  EXPECT_LT(r.losses.back(), r.losses.front());
  const nlohmann::json m = nlohmann::json::parse(readFile(out / "model.json"));
  EXPECT_EQ(m.at("kind"), "click_net");
  EXPECT_EQ(m.at("weights_fnv1a64"), fmt::format("{:016x}", fnv1a(readFile(out / "model.pt"))));
  EXPECT_EQ(m.at("data").at("manifest_fnv1a64"),
            fmt::format("{:016x}", fnv1a(readFile(kData / "quick" / "manifest.json"))));
  EXPECT_EQ(m.at("data").at("decisions"), quickSet().size());
  EXPECT_DOUBLE_EQ(m.at("losses").at("final").get<double>(), r.losses.back());
  EXPECT_DOUBLE_EQ(m.at("losses").at("mean_click_baseline").get<double>(), r.baseline);
  EXPECT_GT(m.at("wall_seconds").get<double>(), 0.0);
}

TEST(Trainer, AnInterruptedRunResumesToTheSameLosses) {
  const ClickTrainResult whole = trainClickNet(quickSet(), request(tmp("whole"), 4));
  const fs::path out = tmp("interrupted");
  struct Interrupt {};
  EXPECT_THROW(trainClickNet(quickSet(), request(out, 4),
                             [](int epoch) {
                               if (epoch == 2) throw Interrupt{};
                             }),
               Interrupt);
  EXPECT_EQ(latestCheckpoint(out.string()), (out / "checkpoints" / "epoch_0002").string());
  EXPECT_FALSE(fs::exists(out / "model.json"));
  // Without --resume the directory is refused; with it, epochs 3-4 run.
  EXPECT_THROW(trainClickNet(quickSet(), request(out, 4)), Error);
  ClickTrainRequest again = request(out, 4);
  again.resume = true;
  const ClickTrainResult resumed = trainClickNet(quickSet(), again);
  EXPECT_EQ(resumed.resumed_epochs, 2);
  ASSERT_EQ(resumed.losses.size(), 4u);
  for (size_t e = 0; e < 4; ++e) EXPECT_DOUBLE_EQ(resumed.losses[e], whole.losses[e]) << "epoch " << e + 1;
  // The newest two checkpoints are kept.
  EXPECT_TRUE(fs::exists(out / "checkpoints" / "epoch_0004"));
  EXPECT_TRUE(fs::exists(out / "checkpoints" / "epoch_0003"));
  EXPECT_FALSE(fs::exists(out / "checkpoints" / "epoch_0002"));
}

TEST(Trainer, AKilledCliRunResumesFromItsLastCheckpoint) {
  const fs::path out = tmp("killed");
  const std::string args = fmt::format("train clicknet --demos {} --scenes {} --out {} --epochs 12 --threads 1",
                                       (kData / "quick").string(), (kData / "homes").string(), out.string());
  // Start, wait for the second checkpoint, kill -9.
  const std::string script = fmt::format(
      "sh -c '{} {} > {}.log 2>&1 & pid=$!; i=0; "
      "while [ ! -f {}/checkpoints/epoch_0002/state.json ] && [ $i -lt 1200 ]; do sleep 0.05; i=$((i+1)); done; "
      "kill -9 $pid; wait $pid; echo status $?'",
      NAVBENCH_CLI, args, out.string(), out.string());
  FILE* p = popen(script.c_str(), "r");
  ASSERT_NE(p, nullptr);
  char buf[256] = {};
  const std::string status = fgets(buf, sizeof buf, p) ? buf : "";
  pclose(p);
  ASSERT_NE(status.find("status 137"), std::string::npos) << "not killed: " << status << readFile(out.string() + ".log");
  EXPECT_FALSE(fs::exists(out / "model.json"));
  const std::string last = latestCheckpoint(out.string());
  ASSERT_FALSE(last.empty());
  const int done = nlohmann::json::parse(readFile(fs::path(last) / "state.json")).at("epoch").get<int>();
  EXPECT_GE(done, 2);
  EXPECT_LT(done, 12);
  const auto r = runCli(args + " --resume");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find(fmt::format("resumed from {} (epoch {} of 12 done)", last, done)), std::string::npos)
      << r.output;
  // Epochs after the checkpoint ran once each: the log shows none before it.
  EXPECT_EQ(r.output.find(fmt::format("epoch {}/12", done)), std::string::npos) << r.output;
  const nlohmann::json m = nlohmann::json::parse(readFile(out / "model.json"));
  const ClickTrainResult whole = trainClickNet(quickSet(), request(tmp("whole12"), 12));
  const auto per_epoch = m.at("losses").at("per_epoch").get<std::vector<double>>();
  ASSERT_EQ(per_epoch.size(), 12u);
  for (size_t e = 0; e < 12; ++e) EXPECT_NEAR(per_epoch[e], whole.losses[e], 1e-9) << "epoch " << e + 1;
}

TEST(Trainer, BadResumesAreNamed) {
  const fs::path out = tmp("bad");
  trainClickNet(quickSet(), request(out, 1));
  ClickTrainRequest other = request(out, 2);
  other.resume = true;
  other.seed = 5;
  try {
    trainClickNet(quickSet(), other);
    FAIL() << "a resume with another seed was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'seed'"), std::string::npos) << e.what();
  }
  std::ofstream(out / "checkpoints" / "epoch_0001" / "state.json") << "{\"epoch\": 1, \"settings\": ";
  other.seed = 0;
  try {
    trainClickNet(quickSet(), other);
    FAIL() << "a truncated checkpoint was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("state.json"), std::string::npos) << e.what();
  }
  const auto r = runCli("train clicknet --demos " + (kData / "quick").string() + " --scenes " +
                        (kData / "homes").string() + " --out " + tmp("p").string() + " --preset huge");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("unknown click-net preset 'huge'"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace navbench::learn
