// Golden hashes of generated homes: the exported .glb bytes and the .json
// sidecar for a few seeds of both scene sets must not change unless
// kHomeGeneratorVersion is bumped (a scene set on disk regenerates only
// stale homes, so a silent change would mix two generators in one set).
#include "scenes/HomeGenerator.h"
#include "scenes/MeshExporter.h"
#include "scenes/SceneSet.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

using namespace navbench;

namespace {

/// FNV-1a, 64 bit.
uint64_t fnv1a(const uint8_t* data, size_t size) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (size_t i = 0; i < size; ++i) {
    h ^= data[i];
    h *= 0x100000001b3ull;
  }
  return h;
}

struct Golden {
  const char* set;
  int index;          ///< position in scenes::sceneSet(set)
  uint64_t glb;       ///< fnv1a of encodeGlb(home.scene)
  uint64_t sidecar;   ///< fnv1a of sidecarJson(name, home)
};

// Recorded from the single-class HomeGenerator.cpp, before it was split into
// floor plan / materials / meshing / furniture / decorations / lighting files
// (generator version 1).
constexpr Golden kGolden[] = {
    {"test", 0, 0x7a48f30634e2618aull, 0xcda6cd5f0b545ff2ull},    // test_00: 5 rooms, every kind
    {"test", 2, 0xd6861464f2347226ull, 0x23cf1edff3a9c737ull},    // test_02: 10 rooms, two baths
    {"train", 3, 0x8039ca21365d3769ull, 0x422dbd6ad2a672d3ull},   // train_003: 6 rooms, a column
    {"train", 12, 0xb85ee7c6583690f9ull, 0x3da70a5569499448ull},  // train_012: 10 rooms, a loop
};

}  // namespace

TEST(HomeGolden, ExportedBytesMatchRecordedHashes) {
  ASSERT_EQ(scenes::kHomeGeneratorVersion, 1) << "generator version bumped: record new golden hashes";
  for (const Golden& g : kGolden) {
    const scenes::SceneSetEntry e = scenes::sceneSet(g.set, g.index + 1).back();
    SCOPED_TRACE(e.name);
    const scenes::Home home = scenes::generateHome(e.seed, e.name);
    const std::vector<uint8_t> glb = scenes::encodeGlb(home.scene);
    const std::string json = scenes::sidecarJson(e.name, home);
    const uint64_t glb_hash = fnv1a(glb.data(), glb.size());
    const uint64_t json_hash = fnv1a(reinterpret_cast<const uint8_t*>(json.data()), json.size());
    EXPECT_EQ(glb_hash, g.glb) << std::hex << "glb hash 0x" << glb_hash << " (" << std::dec << glb.size() << " bytes)";
    EXPECT_EQ(json_hash, g.sidecar) << std::hex << "sidecar hash 0x" << json_hash << " (" << std::dec << json.size()
                                    << " bytes)";
  }
}
