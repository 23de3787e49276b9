// Episode generation by the NRNS protocol: classification thresholds on
// hand-made cases, presets, determinism from the seed, and every generated
// episode meeting the protocol's constraints; generation shared by ranks
// giving one process's episodes.
#include "episodes/Dataset.h"
#include "episodes/EpisodeGenerator.h"
#include "core/Error.h"
#include "episodes/EpisodeTestScenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <condition_variable>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <thread>

using namespace navbench;
using namespace navbench::episodes;

namespace {

GeneratorConfig quickConfig(uint64_t seed, int threads = 0) {
  GeneratorConfig c;
  c.quotas = presetQuotas("quick");
  c.seed = seed;
  c.threads = threads;
  return c;
}

/// The quick preset over the test scenes, generated once per seed.
const std::vector<Episode>& quickEpisodes(uint64_t seed) {
  static std::map<uint64_t, std::vector<Episode>> cache;
  auto it = cache.find(seed);
  if (it == cache.end()) {
    EpisodeGenerator generator(quickConfig(seed));
    it = cache.emplace(seed, generator.generate(navbench::testing::generatorScenes())).first;
    for (int k = 0; k < 6; ++k) EXPECT_EQ(generator.shortfall()[k], 0) << kAllSplits[k].name();
  }
  return it->second;
}

}  // namespace

TEST(Classification, DifficultyBoundaries) {
  EXPECT_FALSE(difficultyFor(1.49).has_value());
  EXPECT_EQ(difficultyFor(1.5), Difficulty::Easy);
  EXPECT_EQ(difficultyFor(2.999), Difficulty::Easy);
  EXPECT_EQ(difficultyFor(3.0), Difficulty::Medium);
  EXPECT_EQ(difficultyFor(4.999), Difficulty::Medium);
  EXPECT_EQ(difficultyFor(5.0), Difficulty::Hard);
  EXPECT_EQ(difficultyFor(10.0), Difficulty::Hard);
  EXPECT_FALSE(difficultyFor(10.001).has_value());
  EXPECT_FALSE(difficultyFor(std::numeric_limits<double>::infinity()).has_value());
  EXPECT_FALSE(difficultyFor(std::nan("")).has_value());
}

TEST(Classification, StraightNeedsLowRatioAndSmallHeadingChange) {
  EXPECT_EQ(pathTypeFor(1.19, 0.0), PathType::Straight);
  EXPECT_EQ(pathTypeFor(1.21, 0.0), PathType::Curved);
  EXPECT_EQ(pathTypeFor(1.2, 0.0), PathType::Curved);  // "< 1.2"
  EXPECT_EQ(pathTypeFor(1.0, 34.0), PathType::Straight);
  EXPECT_EQ(pathTypeFor(1.0, 35.0), PathType::Straight);  // "<= 35"
  EXPECT_EQ(pathTypeFor(1.0, 36.0), PathType::Curved);
  EXPECT_EQ(pathTypeFor(1.19, 36.0), PathType::Curved);
  // NRNS's ratio divides by euclidean + 1e-5.
  EXPECT_DOUBLE_EQ(distanceRatio(2.4, 2.0), 2.4 / 2.00001);
}

TEST(Classification, HeadingDifferenceWrapsAround) {
  const double d = M_PI / 180.0;
  EXPECT_NEAR(headingDifferenceDeg(10 * d, 350 * d), 20.0, 1e-9);
  EXPECT_NEAR(headingDifferenceDeg(-170 * d, 170 * d), 20.0, 1e-9);
  EXPECT_NEAR(headingDifferenceDeg(0.0, M_PI), 180.0, 1e-9);
  EXPECT_NEAR(headingDifferenceDeg(34 * d, 0.0), 34.0, 1e-9);
  // From quaternions [0, sin(a/2), 0, cos(a/2)] as episode files store them.
  Episode e;
  e.start.rotation = quaternionOfYaw(100 * d);
  e.goal.rotation = quaternionOfYaw(-100 * d);
  EXPECT_NEAR(e.headingDifferenceDeg(), 160.0, 1e-9);
  EXPECT_NEAR(yawOfQuaternion(quaternionOfYaw(-2.0)), -2.0, 1e-12);
  EXPECT_THROW(yawOfQuaternion({0, 0, 0, 0}), navbench::Error);
}

TEST(Presets, PaperAndQuick) {
  const SplitQuotas paper = presetQuotas("paper");
  EXPECT_EQ((paper[Split{PathType::Straight, Difficulty::Hard}.index()]), 806);
  int total = 0;
  for (int q : paper) total += q;
  EXPECT_EQ(total, 5 * 1000 + 806);
  for (int q : presetQuotas("quick")) EXPECT_EQ(q, 10);
  EXPECT_THROW(presetQuotas("huge"), navbench::Error);
}

TEST(Presets, MediumIsAHundredPerSplit) {
  const SplitQuotas medium = presetQuotas("medium");
  for (PathType p : {PathType::Straight, PathType::Curved}) {
    for (Difficulty d : {Difficulty::Easy, Difficulty::Medium, Difficulty::Hard}) {
      EXPECT_EQ((medium[Split{p, d}.index()]), 100) << Split{p, d}.name();
    }
  }
  try {
    presetQuotas("huge");
    FAIL() << "no error";
  } catch (const navbench::Error& e) {
    EXPECT_NE(std::string(e.what()).find("medium"), std::string::npos) << e.what();
  }
}

TEST(EpisodeGenerator, QuickPresetFillsEverySplitEvenlyOverScenes) {
  const auto& eps = quickEpisodes(7);
  ASSERT_EQ(eps.size(), 60u);
  std::map<std::pair<int, std::string>, int> per_scene;
  std::set<std::pair<int, std::string>> ids;
  for (const Episode& e : eps) {
    per_scene[{e.split().index(), e.scene_id}]++;
    EXPECT_TRUE(ids.insert({e.split().index(), e.episode_id}).second) << e.episode_id;
  }
  for (const Split& s : kAllSplits) {
    // Two scenes, ten per split: five each.
    EXPECT_EQ((per_scene[{s.index(), "rooms.glb"}]), 5) << s.name();
    EXPECT_EQ((per_scene[{s.index(), "hall.glb"}]), 5) << s.name();
  }
  // NRNS's ids: scene stem + index within the split file.
  EXPECT_EQ(eps.front().episode_id, "rooms_0");
}

TEST(EpisodeGenerator, EveryEpisodeMeetsTheProtocol) {
  const auto& scenes = navbench::testing::generatorScenes();
  std::map<std::string, const nav::Geodesic*> geodesic;
  for (const auto& s : scenes) geodesic[s.scene_id] = s.geodesic.get();
  int from_easy_start = 0;
  // Pose (position and rotation): when the first ten actions are all turns
  // the easy start stands where the start does, facing elsewhere.
  std::set<std::pair<std::array<double, 3>, std::array<double, 4>>> easy_starts;
  for (const Episode& e : quickEpisodes(7)) {
    if (e.easy_start) easy_starts.insert({e.easy_start->position, e.easy_start->rotation});
  }
  for (const Episode& e : quickEpisodes(7)) {
    SCOPED_TRACE(e.split().name() + " " + e.episode_id);
    EXPECT_EQ(checkProtocol(e, *geodesic.at(e.scene_id)), "");
    // Re-derive the constraints here too, from the stored numbers alone.
    EXPECT_GE(e.length_shortest, 1.5);
    EXPECT_LE(e.length_shortest, 10.0);
    EXPECT_LE(std::fabs(e.start.position[1] - e.goal.position[1]), 0.35);
    EXPECT_GE(e.length_shortest + 1e-4, e.euclideanDistance());  // never shorter than the line
    const double ratio = distanceRatio(e.length_shortest, e.euclideanDistance());
    if (e.path_type == PathType::Straight) {
      EXPECT_LT(ratio, 1.2);
      EXPECT_LE(e.headingDifferenceDeg(), 35.0 + 1e-4);
    } else {
      EXPECT_TRUE(ratio >= 1.2 || e.headingDifferenceDeg() > 35.0 - 1e-4);
    }
    const double expect_from = e.difficulty == Difficulty::Easy ? 1.5 : e.difficulty == Difficulty::Medium ? 3.0 : 5.0;
    const double expect_to = e.difficulty == Difficulty::Easy ? 3.0 : e.difficulty == Difficulty::Medium ? 5.0 : 10.0 + 1e-9;
    EXPECT_GE(e.length_shortest, expect_from);
    EXPECT_LT(e.length_shortest, expect_to);
    if (easy_starts.count({e.start.position, e.start.rotation})) {
      ++from_easy_start;
      EXPECT_EQ(e.path_type, PathType::Straight);  // easy starts are kept only when straight
    }
  }
  // The second, easy start is offered and used.
  EXPECT_GT(from_easy_start, 0);
}

TEST(EpisodeGenerator, SameSeedSameBytesWhateverTheThreadCount) {
  const std::string a = episodesToJson(quickEpisodes(7));
  EpisodeGenerator one_thread(quickConfig(7, 1));
  const std::string b = episodesToJson(one_thread.generate(navbench::testing::generatorScenes()));
  EXPECT_EQ(a, b);
  EXPECT_EQ(gzipCompress(a), gzipCompress(b));
  // Another seed gives other episodes.
  EXPECT_NE(a, episodesToJson(quickEpisodes(8)));
}

TEST(EpisodeGenerator, GoalIsWhereTheFollowerStops) {
  const auto& scene = navbench::testing::generatorScenes()[1];
  EpisodeGenerator generator(quickConfig(3));
  sim::SimulatorConfig sc;
  sc.render = false;
  sim::Simulator sim(scene.scene, scene.collision, sc);
  std::mt19937_64 rng(11);
  int checked = 0;
  for (int i = 0; i < 40 && checked < 10; ++i) {
    const auto sample = generator.samplePath(scene, sim, rng);
    if (!sample) continue;
    ++checked;
    // Goal radius 0.05 m, or closer than half a step: no move gets nearer.
    const Eigen::Vector3f d = sample->goal.position - sample->target;
    EXPECT_LT(std::hypot(d.x(), d.z()), 0.125f + 1e-4f);
    EXPECT_LT(sample->steps, 500);
    EXPECT_GE(scene.geodesic->space().islandRadius(sample->start.position), 1.5f);
    if (sample->steps >= 10) {
      EXPECT_TRUE(sample->easy_start.has_value());
    } else {
      EXPECT_FALSE(sample->easy_start.has_value());
    }
    for (const Episode& e : sample->episodes) {
      EXPECT_EQ(e.goal.position[0], static_cast<double>(sample->goal.position.x()));
      EXPECT_NEAR(yawOfQuaternion(e.goal.rotation), sample->goal.yaw, 1e-6);
    }
  }
  EXPECT_EQ(checked, 10);
}

TEST(EpisodeGenerator, NoScenesIsAnError) {
  EpisodeGenerator generator(quickConfig(1));
  EXPECT_THROW(generator.generate({}), navbench::Error);
}

namespace {

/// Ranks as threads of one process: all_gather and barrier meet every
/// thread, as MPI's collectives meet every rank.
class ThreadRanks {
 public:
  explicit ThreadRanks(int ranks) : ranks_(ranks), slots_(static_cast<size_t>(ranks)) {}
  std::vector<std::string> gather(int rank, const std::string& mine) {
    std::unique_lock<std::mutex> lock(mutex_);
    slots_[static_cast<size_t>(rank)] = mine;
    const uint64_t round = round_;
    if (++arrived_ == ranks_) {
      result_ = slots_;
      arrived_ = 0;
      ++round_;
      woken_.notify_all();
    } else {
      woken_.wait(lock, [&] { return round_ != round; });
    }
    return result_;
  }
  GeneratorShard shard(int rank) {
    GeneratorShard s;
    s.rank = rank;
    s.ranks = ranks_;
    s.all_gather = [this, rank](const std::string& mine) { return gather(rank, mine); };
    s.barrier = [this, rank] { gather(rank, ""); };
    return s;
  }

 private:
  int ranks_, arrived_ = 0;
  uint64_t round_ = 0;
  std::vector<std::string> slots_, result_;
  std::mutex mutex_;
  std::condition_variable woken_;
};

}  // namespace

TEST(EpisodeGenerator, ShardedOverRanksGivesTheSameEpisodes) {
  // A 3 x 3 m room has no hard split (5-10 m). With three of them the two
  // other homes' spares do not cover their hard quota: those homes draw more
  // in later passes, so the ranks must also agree on which homes gave up.
  std::vector<GeneratorScene> scenes = navbench::testing::generatorScenes();
  for (const char* id : {"closet_a.glb", "closet_b.glb", "closet_c.glb"})
    scenes.push_back(navbench::testing::prepareScene(id, navbench::testing::boxRoom(0.0f, 0.0f, 3.0f, 3.0f)));
  GeneratorConfig config = quickConfig(11, 1);
  config.max_fruitless_starts = 300;
  EpisodeGenerator single(config);
  const std::vector<Episode> eps = single.generate(scenes);
  const std::string want = episodesToJson(eps);
  std::map<std::string, int> hard;  // hard episodes per home
  for (const Episode& e : eps) hard[e.scene_id] += e.difficulty == Difficulty::Hard ? 1 : 0;
  EXPECT_EQ(hard["closet.glb"], 0);

  EXPECT_EQ(hard["rooms.glb"] + hard["hall.glb"], 20);  // the closet's share made up by the others
  EXPECT_EQ(single.shortfall(), SplitQuotas{});
  for (int ranks : {2, 3}) {
    ThreadRanks world(ranks);
    std::vector<std::string> got(static_cast<size_t>(ranks));
    std::vector<SplitQuotas> shortfall(static_cast<size_t>(ranks));
    std::vector<std::thread> threads;
    for (int r = 0; r < ranks; ++r) {
      threads.emplace_back([&, r] {
        const GeneratorShard shard = world.shard(r);
        std::vector<GeneratorScene> mine = scenes;
        for (size_t s = 0; s < mine.size(); ++s)
          if (!shard.owns(s)) mine[s] = {mine[s].scene_id, nullptr, nullptr, nullptr};  // never touched
        EpisodeGenerator g(config);
        got[static_cast<size_t>(r)] = episodesToJson(g.generate(mine, {}, shard));
        shortfall[static_cast<size_t>(r)] = g.shortfall();
      });
    }
    for (std::thread& t : threads) t.join();
    for (int r = 0; r < ranks; ++r) {
      EXPECT_EQ(got[static_cast<size_t>(r)], want) << "rank " << r << " of " << ranks;
      EXPECT_EQ(shortfall[static_cast<size_t>(r)], single.shortfall()) << "rank " << r << " of " << ranks;
    }
  }
}
