// Dataset files in NRNS's layout: round trip, byte determinism, reading files
// written by NRNS's Python tools, and validation errors that name the file,
// the episode and the field.
#include "episodes/Dataset.h"
#include "episodes/DatasetStats.h"
#include "nav/NavigableSpace.h"
#include "core/Error.h"

#include "support/RunCli.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace navbench;
using namespace navbench::episodes;

namespace {

fs::path tempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("navbench_test_dataset_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string readBytes(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

void writeBytes(const fs::path& p, const std::string& bytes) {
  fs::create_directories(p.parent_path());
  std::ofstream f(p, std::ios::binary);
  f << bytes;
}

Episode makeEpisode(int i, Split split) {
  Episode e;
  e.scene_id = "test_0" + std::to_string(i % 3) + ".glb";
  e.episode_id = "test_0" + std::to_string(i % 3) + "_" + std::to_string(i);
  e.start.position = {0.1 * i, 0.0, -1.0 / 3.0 - i};  // 1/3 checks full double precision
  e.start.rotation = quaternionOfYaw(0.37 * i);
  e.goal.position = {2.5 + i, 0.02, 4.25};
  e.goal.rotation = quaternionOfYaw(-1.1 * i);
  e.length_shortest = 1.5 + 0.731 * i;
  e.path_type = split.path_type;
  e.difficulty = split.difficulty;
  if (i % 2 == 0) {
    StoredPose easy;
    easy.position = {0.5, 0.0, 0.25 * i};
    easy.rotation = quaternionOfYaw(0.2);
    e.easy_start = easy;
  }
  return e;
}

std::vector<Episode> sampleEpisodes() {
  std::vector<Episode> out;
  int i = 0;
  for (const Split& s : kAllSplits) {
    for (int k = 0; k < 3; ++k) out.push_back(makeEpisode(i++, s));
  }
  return out;
}

// One episode as NRNS's generate_test_instances.py writes it with Python's
// json.dump (", " and ": " separators, no "info").
const char* kNrnsEpisode =
    R"({"scene_id": "gibson/Cantwell.glb", "episode_id": "Cantwell_0", )"
    R"("start_position": [-4.252399921417236, 0.1498791128396988, 1.1327699422836304], )"
    R"("start_rotation": [0, 0.9210609940028851, 0, 0.38941834230865057], )"
    R"("goals": [{"position": [-6.071020126342773, 0.1498791128396988, 0.5620471239089966], )"
    R"("rotation": [0.0, 0.9537169507482269, 0.0, 0.3007057995042731]}], )"
    R"("length_shortest": 2.0167322158813477})";

std::string nrnsDocument(const std::string& episode_text) {
  return std::string(R"({"episodes": [)") + episode_text + "]}";
}

/// Expects reading `text` as file `file` to throw an Error mentioning every
/// string in `needles`.
void expectError(const std::string& text, const std::vector<std::string>& needles) {
  const std::string file = "/data/straight/test_easy.json.gz";
  try {
    episodesFromJson(text, file, kAllSplits[0]);
    FAIL() << "no error for: " << text;
  } catch (const navbench::Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(file), std::string::npos) << msg;
    for (const std::string& n : needles) EXPECT_NE(msg.find(n), std::string::npos) << "'" << n << "' not in: " << msg;
  }
}

std::string replaceOnce(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

}  // namespace

TEST(Dataset, SplitPathsFollowNrnsLayout) {
  EXPECT_EQ(splitPath("D", {PathType::Straight, Difficulty::Easy}), "D/straight/test_easy.json.gz");
  EXPECT_EQ(splitPath("D", {PathType::Curved, Difficulty::Hard}), "D/curved/test_hard.json.gz");
  EXPECT_EQ(splitPath("D", {PathType::Curved, Difficulty::Medium}), "D/curved/test_medium.json.gz");
}

TEST(Dataset, RoundTripEqualsWhatWasWritten) {
  const fs::path dir = tempDir("roundtrip");
  const std::vector<Episode> episodes = sampleEpisodes();
  writeDataset(dir.string(), episodes);
  for (const Split& s : kAllSplits) EXPECT_TRUE(fs::is_regular_file(splitPath(dir.string(), s)));
  const std::vector<Episode> back = readDataset(dir.string());
  ASSERT_EQ(back.size(), episodes.size());
  for (size_t i = 0; i < episodes.size(); ++i) {
    EXPECT_EQ(back[i], episodes[i]) << "episode " << i;
    EXPECT_EQ(back[i].start.position[2], -1.0 / 3.0 - static_cast<double>(i));
  }
  EXPECT_TRUE(back[0].easy_start.has_value());
  EXPECT_FALSE(back[1].easy_start.has_value());
  fs::remove_all(dir);
}

TEST(Dataset, SameEpisodesGiveSameBytes) {
  const fs::path a = tempDir("bytes_a");
  const fs::path b = tempDir("bytes_b");
  writeDataset(a.string(), sampleEpisodes());
  writeDataset(b.string(), sampleEpisodes());
  for (const Split& s : kAllSplits) {
    const std::string ba = readBytes(splitPath(a.string(), s));
    const std::string bb = readBytes(splitPath(b.string(), s));
    ASSERT_GT(ba.size(), 10u);
    EXPECT_EQ(ba, bb) << s.name();
    // gzip magic, and a zero mtime (bytes 4..7) so the bytes do not depend on the clock.
    EXPECT_EQ(static_cast<unsigned char>(ba[0]), 0x1f);
    EXPECT_EQ(static_cast<unsigned char>(ba[1]), 0x8b);
    EXPECT_EQ(ba.substr(4, 4), std::string(4, '\0'));
  }
  // Different content gives different bytes.
  auto changed = sampleEpisodes();
  changed[0].length_shortest += 0.001;
  writeDataset(b.string(), changed);
  EXPECT_NE(readBytes(splitPath(a.string(), kAllSplits[0])), readBytes(splitPath(b.string(), kAllSplits[0])));
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(Dataset, ReadsNrnsFilesUnchanged) {
  const fs::path dir = tempDir("nrns");
  // NRNS's files are written with Python's gzip module, which stores the
  // original name and an mtime: use a different header than ours to be sure
  // any gzip is accepted. Plain gzipCompress output is fine for the body.
  const std::string text = nrnsDocument(kNrnsEpisode);
  writeBytes(dir / "curved" / "test_medium.json.gz", gzipCompress(text));
  const auto episodes = readDataset(dir.string());
  ASSERT_EQ(episodes.size(), 1u);
  const Episode& e = episodes[0];
  EXPECT_EQ(e.scene_id, "gibson/Cantwell.glb");
  EXPECT_EQ(e.episode_id, "Cantwell_0");
  EXPECT_EQ(e.path_type, PathType::Curved);
  EXPECT_EQ(e.difficulty, Difficulty::Medium);
  EXPECT_DOUBLE_EQ(e.start.position[0], -4.252399921417236);
  EXPECT_DOUBLE_EQ(e.goal.rotation[1], 0.9537169507482269);
  EXPECT_DOUBLE_EQ(e.length_shortest, 2.0167322158813477);
  EXPECT_FALSE(e.easy_start.has_value());
  // yaw of [0, sin(a/2), 0, cos(a/2)] is a.
  EXPECT_NEAR(yawOfQuaternion(e.start.rotation), 2.0 * std::atan2(0.9210609940028851, 0.38941834230865057), 1e-9);
  // Uncompressed JSON with the .json.gz name (some tools do this) also reads.
  writeBytes(dir / "curved" / "test_medium.json.gz", text);
  EXPECT_EQ(readDataset(dir.string()).size(), 1u);
  // Concatenated gzip members (gzip -c a b) read as one document.
  const std::string half = text.substr(0, text.size() / 2);
  writeBytes(dir / "curved" / "test_medium.json.gz",
             gzipCompress(half) + gzipCompress(text.substr(half.size())));
  EXPECT_EQ(readDataset(dir.string()).size(), 1u);
  fs::remove_all(dir);
}

TEST(Dataset, MalformedJsonNamesFileAndNearestEpisode) {
  // A cut-off document: the error says where, near which episode and field.
  std::string text = nrnsDocument(kNrnsEpisode);
  text = replaceOnce(text, "[-6.071020126342773, 0.1498791128396988,", "[-6.071020126342773, 0.14987 0.3,");
  expectError(text, {"malformed JSON", "Cantwell_0", "position"});
  expectError("{\"episodes\": [", {"malformed JSON"});
  expectError("[1, 2]", {"top level"});
  expectError("{\"items\": []}", {"'episodes'", "missing"});
}

TEST(Dataset, MissingFieldsNameEpisodeAndField) {
  for (const std::string field : {"start_position", "start_rotation", "goals", "length_shortest", "scene_id"}) {
    // Drop the field by renaming its key.
    const std::string text = replaceOnce(nrnsDocument(kNrnsEpisode), "\"" + field + "\"", "\"x_" + field + "\"");
    expectError(text, {"Cantwell_0", "'" + field + "'", "missing"});
  }
  // Without an id the episode is named by its index.
  expectError(replaceOnce(nrnsDocument(kNrnsEpisode), "\"episode_id\"", "\"id\""),
              {"episode #0", "'episode_id'", "missing"});
  expectError(replaceOnce(nrnsDocument(kNrnsEpisode), "\"rotation\": [0.0,", "\"rot\": [0.0,"),
              {"Cantwell_0", "'goals[0].rotation'", "missing"});
}

TEST(Dataset, NanAndBadValuesNameEpisodeAndField) {
  // Python's json writes NaN as a bare token.
  expectError(replaceOnce(nrnsDocument(kNrnsEpisode), "0.1498791128396988, 1.1327699422836304", "NaN, 1.1327699422836304"),
              {"Cantwell_0", "'start_position[1]'", "NaN"});
  expectError(replaceOnce(nrnsDocument(kNrnsEpisode), "2.0167322158813477", "Infinity"),
              {"Cantwell_0", "'length_shortest'", "Infinity"});
  expectError(replaceOnce(nrnsDocument(kNrnsEpisode), "[0.0, 0.9537169507482269, 0.0, 0.3007057995042731]", "[0, 0, 0, 0]"),
              {"Cantwell_0", "'goals[0].rotation'", "zero quaternion"});
  expectError(replaceOnce(nrnsDocument(kNrnsEpisode), "[-4.252399921417236, 0.1498791128396988, 1.1327699422836304]", "[1, 2]"),
              {"Cantwell_0", "'start_position'", "3 numbers"});
  expectError(replaceOnce(nrnsDocument(kNrnsEpisode), "2.0167322158813477", "\"far\""),
              {"Cantwell_0", "'length_shortest'", "number"});
  expectError(replaceOnce(nrnsDocument(kNrnsEpisode), "2.0167322158813477", "-1.0"),
              {"Cantwell_0", "'length_shortest'", "negative"});
  // Duplicate ids within a file.
  expectError(std::string(R"({"episodes": [)") + kNrnsEpisode + ", " + kNrnsEpisode + "]}",
              {"Cantwell_0", "'episode_id'", "duplicated"});
}

TEST(Dataset, CorruptOrMissingFilesNameTheFile) {
  const fs::path dir = tempDir("corrupt");
  const std::string gz = gzipCompress(nrnsDocument(kNrnsEpisode));
  const fs::path path = dir / "straight" / "test_easy.json.gz";
  writeBytes(path, gz.substr(0, gz.size() / 2));
  try {
    readDataset(dir.string());
    FAIL() << "truncated gzip accepted";
  } catch (const navbench::Error& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("gzip"), std::string::npos) << e.what();
  }
  fs::remove_all(dir / "straight");
  EXPECT_THROW(readDataset(dir.string()), navbench::Error);            // no split files
  EXPECT_THROW(readDataset((dir / "nope").string()), navbench::Error);  // no dir
  fs::remove_all(dir);
}

TEST(Dataset, SceneIdsResolveAgainstSceneDirectory) {
  const fs::path dir = tempDir("scenes");
  writeBytes(dir / "Cantwell.glb", "x");
  writeBytes(dir / "mp3d" / "17DRP5sb8fy" / "17DRP5sb8fy.glb", "x");
  writeBytes(dir / "Denmark.obj", "x");
  const std::string d = dir.string();
  EXPECT_EQ(findScenePath("gibson/Cantwell.glb", d), (dir / "Cantwell.glb").string());
  EXPECT_EQ(findScenePath("Cantwell.glb", d), (dir / "Cantwell.glb").string());
  EXPECT_EQ(findScenePath("Cantwell", d), (dir / "Cantwell.glb").string());
  EXPECT_EQ(findScenePath("data/scene_datasets/gibson/Cantwell.glb", d), (dir / "Cantwell.glb").string());
  EXPECT_EQ(findScenePath("mp3d/17DRP5sb8fy/17DRP5sb8fy.glb", d),
            (dir / "mp3d" / "17DRP5sb8fy" / "17DRP5sb8fy.glb").string());
  EXPECT_EQ(findScenePath("Denmark", d), (dir / "Denmark.obj").string());
  EXPECT_EQ(findScenePath((dir / "Cantwell.glb").string(), "/nonexistent"), (dir / "Cantwell.glb").string());
  EXPECT_EQ(findScenePath("gibson/Nowhere.glb", d), "");

  Episode e = makeEpisode(0, kAllSplits[0]);
  e.scene_id = "gibson/Nowhere.glb";
  try {
    resolveScenePath(e, d, "eps/straight/test_easy.json.gz");
    FAIL() << "missing scene accepted";
  } catch (const navbench::Error& err) {
    const std::string msg = err.what();
    EXPECT_NE(msg.find("eps/straight/test_easy.json.gz"), std::string::npos) << msg;
    EXPECT_NE(msg.find(e.episode_id), std::string::npos) << msg;
    EXPECT_NE(msg.find("'scene_id'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("gibson/Nowhere.glb"), std::string::npos) << msg;
  }
  fs::remove_all(dir);
}

TEST(DatasetStats, CountsAndHistogramsMatchHandComputedValues) {
  std::vector<Episode> eps;
  auto add = [&](Split s, double geo, double dx, double yaw_goal, const char* scene) {
    Episode e;
    e.scene_id = scene;
    e.episode_id = std::to_string(eps.size());
    e.start.position = {0, 0, 0};
    e.goal.position = {dx, 0, 0};
    e.start.rotation = quaternionOfYaw(0.0);
    e.goal.rotation = quaternionOfYaw(yaw_goal);
    e.length_shortest = geo;
    e.path_type = s.path_type;
    e.difficulty = s.difficulty;
    eps.push_back(e);
  };
  const Split se{PathType::Straight, Difficulty::Easy};
  const Split ch{PathType::Curved, Difficulty::Hard};
  add(se, 2.0, 2.0, 0.0, "a");           // ratio ~1.0
  add(se, 2.3, 2.0, 0.5, "b");           // ratio ~1.15, heading 28.6 deg
  add(ch, 10.0, 4.0, M_PI, "a");         // ratio ~2.5, heading 180
  const auto stats = computeStats(eps);
  ASSERT_EQ(stats.size(), 6u);
  EXPECT_EQ(stats[0].episodes, 2);
  EXPECT_EQ(stats[0].scenes, 2);
  EXPECT_NEAR(stats[0].geodesic.mean, 2.15, 1e-12);
  EXPECT_EQ(stats[0].geodesic_hist.counts[0], 0);  // [1.5, 2.0)
  EXPECT_EQ(stats[0].geodesic_hist.counts[1], 2);  // [2.0, 2.5) holds 2.0 and 2.3
  EXPECT_EQ(stats[0].ratio_hist.counts[0], 1);     // [0.9, 1.05): 2.0 / 2.00001
  EXPECT_EQ(stats[0].ratio_hist.counts[2], 1);     // [1.1, 1.15): 2.3 / 2.00001 = 1.149994
  EXPECT_NEAR(stats[0].heading_deg.max, 0.5 * 180.0 / M_PI, 1e-6);
  EXPECT_EQ(stats[5].episodes, 1);
  EXPECT_EQ(stats[5].geodesic_hist.counts.back(), 1);  // 10.0 is in the last bin
  EXPECT_EQ(stats[5].geodesic_hist.above, 0);
  EXPECT_EQ(stats[5].ratio_hist.counts.back(), 1);     // [2, 3)
  EXPECT_EQ(stats[5].heading_hist.counts.back(), 1);   // [180, 195) holds 180
  EXPECT_NEAR(stats[5].heading_deg.max, 180.0, 1e-9);
  EXPECT_EQ(stats[2].episodes, 0);
  const std::string text = formatStats(stats);
  EXPECT_NE(text.find("straight/easy"), std::string::npos);
  EXPECT_NE(statsToJson(stats).find("\"total\": 3"), std::string::npos);
}

TEST(Dataset, StartOrGoalOffTheNavigableSpaceNamesEpisodeAndField) {
  // A 2 x 2 m navigable square at y = 0 (x, z in [0, 2]).
  const std::vector<uint8_t> mask(40 * 40, 1);
  const auto space = nav::NavigableSpace::fromMask(mask, 40, 40, 0.0f, 0.0f, 0.05f);
  Episode e = makeEpisode(0, kAllSplits[0]);
  e.start.position = {1.0, 0.0, 1.0};
  e.goal.position = {1.5, 0.0, 0.5};
  EXPECT_NO_THROW(validateNavigable({e}, *space, "f.json.gz"));
  auto expectBad = [&](const Episode& bad, const std::string& field) {
    try {
      validateNavigable({e, bad}, *space, "f.json.gz");
      FAIL() << "accepted " << field;
    } catch (const navbench::Error& err) {
      const std::string msg = err.what();
      EXPECT_NE(msg.find("f.json.gz"), std::string::npos) << msg;
      EXPECT_NE(msg.find("'" + bad.episode_id + "'"), std::string::npos) << msg;
      EXPECT_NE(msg.find("'" + field + "'"), std::string::npos) << msg;
      EXPECT_NE(msg.find("not navigable"), std::string::npos) << msg;
    }
  };
  Episode off = e;
  off.episode_id = "far_goal";
  off.goal.position = {5.0, 0.0, 5.0};
  expectBad(off, "goals[0].position");
  off = e;
  off.episode_id = "floating_start";
  off.start.position = {1.0, 2.0, 1.0};  // above the floor
  expectBad(off, "start_position");
  // Within the tolerance (0.1 m) of the square still passes: agents pressed
  // against a wall stand slightly off the map.
  off = e;
  off.start.position = {2.05, 0.0, 1.0};
  EXPECT_NO_THROW(validateNavigable({off}, *space, "f.json.gz"));
}

namespace {

int runCli(const std::string& args, std::string* output = nullptr) {
  const navbench::testing::CliResult r = navbench::testing::runCli(args);
  if (output) *output = r.output;
  return r.code;
}

}  // namespace

TEST(EpisodesCli, GenerateIsDeterministicAndStatsAndValidateRead) {
  const fs::path dir = tempDir("cli");
  const std::string scenes = (dir / "scenes").string();
  ASSERT_EQ(runCli("scenes generate --set test --count 2 --out " + scenes), 0);
  std::string out;
  for (const char* name : {"a", "b"}) {
    ASSERT_EQ(runCli("episodes generate --scenes " + scenes + " --preset quick --seed 3 --out " +
                         (dir / name).string(), &out), 0) << out;
  }
  EXPECT_NE(out.find("episodes 60/60"), std::string::npos) << out;  // progress on stderr
  for (const Split& s : kAllSplits) {
    EXPECT_EQ(readBytes(splitPath((dir / "a").string(), s)), readBytes(splitPath((dir / "b").string(), s)));
  }
  EXPECT_EQ(readBytes(dir / "a" / "generation.json"), readBytes(dir / "b" / "generation.json"));
  EXPECT_EQ(readDataset((dir / "a").string()).size(), 60u);

  ASSERT_EQ(runCli("episodes stats --json " + (dir / "a").string(), &out), 0) << out;
  EXPECT_NE(out.find("\"total\": 60"), std::string::npos) << out;
  ASSERT_EQ(runCli("episodes stats " + (dir / "a").string(), &out), 0) << out;
  EXPECT_NE(out.find("straight/hard"), std::string::npos) << out;

  ASSERT_EQ(runCli("episodes validate " + (dir / "a").string() + " --scenes " + scenes, &out), 0) << out;
  EXPECT_NE(out.find("ok: 60 episodes"), std::string::npos) << out;
  fs::remove(fs::path(scenes) / "test_01.glb");
  EXPECT_NE(runCli("episodes validate " + (dir / "a").string() + " --scenes " + scenes, &out), 0);
  EXPECT_NE(out.find("test_01.glb"), std::string::npos) << out;
  EXPECT_NE(out.find("not found"), std::string::npos) << out;
  fs::remove_all(dir);
}

TEST(EpisodesCli, BadInputExitsNonZeroWithAMessage) {
  std::string out;
  EXPECT_NE(runCli("episodes stats /nonexistent/episodes", &out), 0);
  EXPECT_NE(out.find("/nonexistent/episodes"), std::string::npos) << out;
  EXPECT_NE(runCli("episodes generate --scenes /nonexistent --preset quick --out /tmp/x", &out), 0);
  EXPECT_NE(out.find("/nonexistent"), std::string::npos) << out;
  const fs::path dir = tempDir("cli_bad");
  EXPECT_NE(runCli("episodes generate --scenes " + dir.string() + " --preset huge --out /tmp/x", &out), 0);
  EXPECT_NE(out.find("huge"), std::string::npos) << out;
  EXPECT_NE(runCli("episodes generate --scenes " + dir.string() + " --preset quick --out /tmp/x", &out), 0);
  EXPECT_NE(out.find("no scene files"), std::string::npos) << out;
  EXPECT_NE(runCli("episodes stats --bogus-flag " + dir.string(), &out), 0);
  fs::remove_all(dir);
}
