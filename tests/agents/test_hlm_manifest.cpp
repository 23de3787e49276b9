// The HLM's manifest type (the only code that knows its model.json's keys):
// the shipped one reads and writes back unchanged; bad fields are named.
#include "agents/feudalnav/HlmManifest.h"
#include "core/Error.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace navbench::feudalnav {
namespace {

const std::string kShipped = NAVBENCH_SOURCE_DIR "/models/feudalnav-cpu/hlm/model.json";

std::string fileText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// parseHlmManifest's error for `text`, or "no error".
std::string parseError(const std::string& text) {
  try {
    parseHlmManifest(text, "m.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(HlmManifest, TheShippedManifestRoundTrips) {
  const std::string text = fileText(kShipped);
  ASSERT_FALSE(text.empty());
  const HlmManifest m = readHlmManifest(kShipped);
  EXPECT_EQ(m.preset.name, "cpu");
  EXPECT_EQ(m.preset.groups, 2048);
  ASSERT_TRUE(m.mpm.has_value());
  EXPECT_DOUBLE_EQ(m.mpm->sigma_px, 64.0);
  ASSERT_TRUE(m.cluster_alpha.has_value());
  EXPECT_DOUBLE_EQ(*m.cluster_alpha, 0.35);
  EXPECT_EQ(m.held_out_homes.size(), 5u);
  EXPECT_EQ(m.decisions, 25528u);
  EXPECT_TRUE(m.moco_trained);
  // Written back, it is the same document, and the same text as `train hlm` wrote.
  EXPECT_EQ(nlohmann::json::parse(hlmManifestText(m)), nlohmann::json::parse(text));
  EXPECT_EQ(hlmManifestText(m), text);
  const std::string out = (std::filesystem::path(::testing::TempDir()) / "hlm_model.json").string();
  writeHlmManifest(out, m);
  EXPECT_EQ(hlmManifestText(readHlmManifest(out)), text);
}

TEST(HlmManifest, ExtrasAndANullR2RoundTrip) {
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(fileText(kShipped));
  j["imitator_r2"] = nullptr;  // no held-out frames
  j["note"] = {{"by", "hand"}};
  const HlmManifest m = parseHlmManifest(j.dump(), "m.json");
  EXPECT_TRUE(std::isnan(m.imitator_r2));
  EXPECT_EQ(nlohmann::json::parse(hlmManifestText(m)), nlohmann::json::parse(j.dump()));
  // A set alpha is what the written clusters say.
  HlmManifest changed = m;
  changed.cluster_alpha = 0.5;
  EXPECT_EQ(nlohmann::json::parse(hlmManifestText(changed)).at("clusters").at("alpha"), 0.5);
}

TEST(HlmManifest, TheMapLeversAreWrittenOnlyWhenOn) {
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(fileText(kShipped));
  EXPECT_FALSE(j.at("config").contains("instance_weight"));  // off: the shipped text is unchanged (test above)
  j["config"]["instance_weight"] = 0.25;
  j["config"]["temporal_window"] = 4;
  const HlmManifest m = parseHlmManifest(j.dump(), "m.json");
  EXPECT_DOUBLE_EQ(m.preset.instance_weight, 0.25);
  EXPECT_EQ(m.preset.temporal_window, 4);
  const nlohmann::json back = nlohmann::json::parse(hlmManifestText(m)).at("config");
  EXPECT_EQ(back.at("instance_weight"), 0.25);
  EXPECT_EQ(back.at("temporal_window"), 4);
  for (const auto& [key, value] : {std::pair<const char*, double>{"instance_weight", -1.0}, {"temporal_window", 1.0}}) {
    nlohmann::ordered_json bad = j;
    bad["config"][key] = value;
    const std::string e = parseError(bad.dump());
    EXPECT_NE(e.find(key), std::string::npos) << e;
  }
}

TEST(HlmManifest, BadFieldsAreNamedWithTheFile) {
  const nlohmann::ordered_json shipped = nlohmann::ordered_json::parse(fileText(kShipped));
  auto with = [&](auto edit) {
    nlohmann::ordered_json j = shipped;
    edit(j);
    return parseError(j.dump());
  };
  EXPECT_NE(parseError("{").find("m.json"), std::string::npos);
  const std::string kind = with([](auto& j) { j["kind"] = "feudalnav"; });
  EXPECT_NE(kind.find("'m.json' is not an HLM model (kind 'feudalnav')"), std::string::npos) << kind;
  const std::string seed = with([](auto& j) { j["config"]["seed"] = "zero"; });
  EXPECT_NE(seed.find("m.json: field 'config.seed' is a string, expected a number"), std::string::npos) << seed;
  const std::string homes = with([](auto& j) { j["data"].erase("held_out_homes"); });
  EXPECT_NE(homes.find("m.json: missing field 'data.held_out_homes'"), std::string::npos) << homes;
  const std::string alpha = with([](auto& j) { j["clusters"]["alpha"] = "high"; });
  EXPECT_NE(alpha.find("m.json: field 'clusters.alpha' is a string"), std::string::npos) << alpha;
  const std::string groups = with([](auto& j) { j["config"]["groups"] = 1e300; });
  EXPECT_NE(groups.find("m.json: field 'config' is malformed"), std::string::npos) << groups;
  EXPECT_NE(groups.find("groups"), std::string::npos) << groups;
  const std::string mpm = with([](auto& j) { j["config"]["mpm"]["width"] = "wide"; });
  EXPECT_NE(mpm.find("m.json: field 'config.mpm' is malformed"), std::string::npos) << mpm;
  const std::string missing = [] {
    try {
      readHlmManifest("/nonexistent/model.json");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  }();
  EXPECT_NE(missing.find("/nonexistent/model.json"), std::string::npos) << missing;
}

}  // namespace
}  // namespace navbench::feudalnav
