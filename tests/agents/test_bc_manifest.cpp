// BC's manifest type (the only code that knows its model.json's keys): the
// shipped bc_gru and bc_metric_map ones read and write back unchanged; bad
// fields are named.
#include "agents/bc/BcManifest.h"
#include "core/Error.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace navbench::bc {
namespace {

const std::string kModels = NAVBENCH_SOURCE_DIR "/models";

std::string fileText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// parseBcManifest's error for `text`, or "no error".
std::string parseError(const std::string& text) {
  try {
    parseBcManifest(text, "m.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(BcManifest, TheShippedManifestsRoundTrip) {
  for (const char* name : {"bc_gru", "bc_metric_map"}) {
    SCOPED_TRACE(name);
    const std::string path = kModels + "/" + name + "-cpu/model.json";
    const std::string text = fileText(path);
    ASSERT_FALSE(text.empty());
    const BcManifest m = readBcManifest(path);
    EXPECT_STREQ(bcKindName(m.kind), name);
    EXPECT_EQ(m.preset.name, "cpu");
    EXPECT_EQ(m.feature_dim, 128);
    EXPECT_EQ(m.encoder_hlm, "../feudalnav-cpu/hlm");
    EXPECT_EQ(m.map.has_value(), m.kind == BcKind::MetricMap);
    EXPECT_FALSE(m.history.empty());
    EXPECT_FALSE(m.resumed_from_epoch.has_value());  // trained before it was recorded
    // Written back, it is the same document, and the same text as `train` wrote.
    EXPECT_EQ(nlohmann::json::parse(bcManifestText(m)), nlohmann::json::parse(text));
    EXPECT_EQ(bcManifestText(m), text);
    const std::string out = (std::filesystem::path(::testing::TempDir()) / "bc_model.json").string();
    writeBcManifest(out, m);
    EXPECT_EQ(bcManifestText(readBcManifest(out)), text);
  }
}

TEST(BcManifest, NullFiguresAndExtrasRoundTrip) {
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(fileText(kModels + "/bc_gru-cpu/model.json"));
  j["held_out_accuracy"] = nullptr;  // nothing held out
  j["history"][0]["val_loss"] = nullptr;
  j["resumed_from_epoch"] = 3;
  j["note"] = {1, 2};
  const BcManifest m = parseBcManifest(j.dump(), "m.json");
  EXPECT_TRUE(std::isnan(m.held_out_accuracy));
  EXPECT_TRUE(std::isnan(m.history[0].val_loss));
  EXPECT_EQ(m.resumed_from_epoch, 3);
  EXPECT_EQ(nlohmann::json::parse(bcManifestText(m)), nlohmann::json::parse(j.dump()));
}

TEST(BcManifest, BadFieldsAreNamedWithTheFile) {
  const nlohmann::ordered_json shipped = nlohmann::ordered_json::parse(fileText(kModels + "/bc_metric_map-cpu/model.json"));
  auto with = [&](auto edit) {
    nlohmann::ordered_json j = shipped;
    edit(j);
    return parseError(j.dump());
  };
  EXPECT_NE(parseError("{").find("m.json"), std::string::npos);
  const std::string kind = with([](auto& j) { j["kind"] = "feudalnav"; });
  EXPECT_NE(kind.find("'m.json' is not a BC model (kind 'feudalnav')"), std::string::npos) << kind;
  const std::string dim = with([](auto& j) { j["config"]["feature_dim"] = "128"; });
  EXPECT_NE(dim.find("m.json: field 'config.feature_dim' is a string, expected a number"), std::string::npos) << dim;
  const std::string hash = with([](auto& j) { j["encoder"].erase("weights_fnv1a64"); });
  EXPECT_NE(hash.find("m.json: missing field 'encoder.weights_fnv1a64'"), std::string::npos) << hash;
  const std::string map = with([](auto& j) { j["config"]["map"]["size"] = 2.5; });
  EXPECT_NE(map.find("m.json: field 'config.map' is malformed"), std::string::npos) << map;
  const std::string epoch = with([](auto& j) { j["history"][1]["loss"] = "low"; });
  EXPECT_NE(epoch.find("m.json: field 'history[1].loss' is a string, expected a number"), std::string::npos) << epoch;
}

}  // namespace
}  // namespace navbench::bc
