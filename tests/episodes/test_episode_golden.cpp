// A golden hash of the episodes generated in one built-in home, so a change
// of compiler (GCC or clang; scripts/check-clang.sh builds this test with
// clang) or of the generator shows as a changed benchmark, not silently.
// The home is rebuilt from its seed exactly as `scenes generate` makes it;
// the hash was recorded from a GCC 12 build.
#include "core/Hash.h"
#include "episodes/Dataset.h"
#include "episodes/EpisodeGenerator.h"
#include "nav/Geodesic.h"
#include "nav/NavigableSpace.h"
#include "scenes/HomeGenerator.h"
#include "scenes/SceneSet.h"
#include "sim/CollisionWorld.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <string>

using namespace navbench;

TEST(EpisodeGolden, EpisodesOfTheFirstTestHomeMatchTheRecordedHash) {
  const scenes::SceneSetEntry e = scenes::sceneSet("test", 1).front();
  scenes::Home home = scenes::generateHome(e.seed, e.name);
  episodes::GeneratorScene g;
  g.scene_id = e.name + ".glb";
  g.scene = std::make_shared<const sim::Scene>(std::move(home.scene));
  g.collision = std::make_shared<const sim::CollisionWorld>(*g.scene);
  g.geodesic = std::make_shared<const nav::Geodesic>(nav::NavigableSpace::build(*g.scene));
  episodes::GeneratorConfig config;
  config.quotas = episodes::presetQuotas("quick");
  config.threads = 1;
  const std::string json = episodes::episodesToJson(episodes::EpisodeGenerator(config).generate({g}));
  ASSERT_FALSE(json.empty());
  EXPECT_EQ(fnv1a(json), 0xb02f110a64a01270ull) << std::hex << "episodes hash 0x" << fnv1a(json) << " (" << std::dec
                                 << json.size() << " bytes)";
}
