#include "scenes/SceneSet.h"
#include "core/Error.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

using namespace navbench;
namespace fs = std::filesystem;

namespace {
fs::path freshDir(const std::string& tag) {
  fs::path d = fs::temp_directory_path() / ("navbench_sceneset_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}
std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}
}  // namespace

TEST(SceneSet, NamesSizesAndDisjointSeeds) {
  const auto test = scenes::sceneSet("test");
  const auto train = scenes::sceneSet("train");
  ASSERT_EQ(test.size(), 14u);
  ASSERT_EQ(train.size(), 50u);
  EXPECT_EQ(test.front().name, "test_00");
  EXPECT_EQ(test.back().name, "test_13");
  EXPECT_EQ(train.front().name, "train_000");
  std::set<uint64_t> seeds;
  for (const auto& e : test) seeds.insert(e.seed);
  for (const auto& e : scenes::sceneSet("train", 1000)) seeds.insert(e.seed);
  EXPECT_EQ(seeds.size(), 1014u) << "test and train seeds must be disjoint";
  // A prefix of a set is the same homes.
  EXPECT_EQ(scenes::sceneSet("train", 3)[2].seed, train[2].seed);
}

TEST(SceneSet, BadNamesAndCounts) {
  EXPECT_THROW(scenes::sceneSet("val"), Error);
  EXPECT_THROW(scenes::sceneSet("test", 0), Error);
  EXPECT_THROW(scenes::sceneSet("test", 15), Error);
  try {
    scenes::sceneSet("bogus");
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bogus"), std::string::npos);
  }
}

TEST(SceneSet, GeneratesSidecarsAndSkipsCurrentHomes) {
  const fs::path dir = freshDir("gen");
  auto first = scenes::generateSceneSet("test", 2, dir.string());
  ASSERT_EQ(first.size(), 2u);
  for (const auto& e : first) {
    EXPECT_FALSE(e.skipped);
    EXPECT_GT(e.triangles, 0u);
    EXPECT_TRUE(fs::is_regular_file(dir / (e.name + ".glb")));
  }
  const scenes::Sidecar s = scenes::readSidecar((dir / "test_01.json").string());
  EXPECT_EQ(s.name, "test_01");
  EXPECT_EQ(s.seed, scenes::sceneSet("test")[1].seed);
  EXPECT_EQ(s.generator_version, scenes::kHomeGeneratorVersion);
  ASSERT_GE(s.rooms.size(), 3u);
  for (const auto& r : s.rooms) {
    EXPECT_TRUE(r.footprint.contains(r.free_position.x(), r.free_position.z())) << r.name;
    EXPECT_FLOAT_EQ(r.free_position.y(), 0.0f);
  }
  const std::string glb1 = slurp(dir / "test_01.glb");

  // Second run: nothing to do. Progress is reported for each home.
  size_t calls = 0;
  auto second = scenes::generateSceneSet("test", 2, dir.string(), [&](size_t done, size_t total, const scenes::GeneratedEntry&) {
    ++calls;
    EXPECT_EQ(total, 2u);
    EXPECT_EQ(done, calls);
  });
  EXPECT_EQ(calls, 2u);
  EXPECT_TRUE(second[0].skipped && second[1].skipped);

  // A stale sidecar (other seed) and a missing glb are regenerated, identically.
  std::string side = slurp(dir / "test_00.json");
  const std::string seed = std::to_string(scenes::sceneSet("test")[0].seed);
  side.replace(side.find(seed), seed.size(), "12345");
  std::ofstream(dir / "test_00.json") << side;
  fs::remove(dir / "test_01.glb");
  auto third = scenes::generateSceneSet("test", 3, dir.string());
  EXPECT_FALSE(third[0].skipped);
  EXPECT_FALSE(third[1].skipped);
  EXPECT_FALSE(third[2].skipped);
  EXPECT_EQ(slurp(dir / "test_01.glb"), glb1);
  EXPECT_EQ(scenes::readSidecar((dir / "test_00.json").string()).seed, scenes::sceneSet("test")[0].seed);
  fs::remove_all(dir);
}

TEST(SceneSet, UnwritableDirectoryAndBadSidecars) {
  EXPECT_THROW(scenes::generateSceneSet("test", 1, "/proc/navbench_no"), Error);
  const fs::path dir = freshDir("bad");
  fs::create_directories(dir);
  std::ofstream(dir / "broken.json") << "{\"name\": \"x\", \"seed\": ";
  try {
    scenes::readSidecar((dir / "broken.json").string());
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("broken.json"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "noseed.json") << R"({"name": "x", "generator_version": 1})";
  EXPECT_THROW(scenes::readSidecar((dir / "noseed.json").string()), Error);
  EXPECT_THROW(scenes::readSidecar((dir / "missing.json").string()), Error);
  EXPECT_FALSE(scenes::sidecarIsCurrent((dir / "broken.json").string(), 1));
  fs::remove_all(dir);
}
