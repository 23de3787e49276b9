// The manifest types of FeudalNav's lower tiers (the only code that knows
// their model.json's keys): the shipped WayNet's and Cl worker's read and
// write back unchanged; bad fields are named.
#include "agents/feudalnav/WayNetManifest.h"
#include "core/Error.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace navbench::feudalnav {
namespace {

const std::string kWayNet = NAVBENCH_SOURCE_DIR "/models/feudalnav-cpu/waynet-H-rgbd-m/model.json";
const std::string kWorker = NAVBENCH_SOURCE_DIR "/models/feudalnav-cpu/worker-cl/model.json";

std::string fileText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// `parse`'s error for `text`, or "no error".
template <class Parse>
std::string parseError(Parse parse, const std::string& text) {
  try {
    parse(text, "m.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(WayNetManifest, TheShippedManifestRoundTrips) {
  const std::string text = fileText(kWayNet);
  ASSERT_FALSE(text.empty());
  const WayNetManifest m = readWayNetManifest(kWayNet);
  EXPECT_EQ(m.weights, "waynet.pt");
  EXPECT_EQ(m.preset.name, "cpu");
  EXPECT_EQ(m.preset.width, 96);
  EXPECT_EQ(m.input, WayNetInput::RgbdM);
  EXPECT_EQ(m.map, MpmVariant::Heat);
  EXPECT_EQ(m.channels, 7);
  EXPECT_EQ(m.held_out_homes.size(), 5u);
  EXPECT_EQ(m.preset.head, "heatmap");
  EXPECT_EQ(m.preset.grid_cols, 20);
  EXPECT_EQ(m.preset.grid_rows, 15);
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(m.figures).at("pixel_error_640x480").get<double>(), 132.8922681081801);
  // Written back, it is the same document, and the same text as `train feudalnav` wrote.
  EXPECT_EQ(nlohmann::json::parse(wayNetManifestText(m)), nlohmann::json::parse(text));
  EXPECT_EQ(wayNetManifestText(m), text);
  const std::string out = (std::filesystem::path(::testing::TempDir()) / "waynet_model.json").string();
  writeWayNetManifest(out, m);
  EXPECT_EQ(wayNetManifestText(readWayNetManifest(out)), text);
}

TEST(WorkerManifest, TheShippedManifestRoundTrips) {
  const std::string text = fileText(kWorker);
  ASSERT_FALSE(text.empty());
  const WorkerManifest m = readWorkerManifest(kWorker);
  EXPECT_EQ(m.weights, "worker.pt");
  EXPECT_EQ(m.preset.name, "cpu");
  EXPECT_EQ(m.preset.depth_width, 32);
  EXPECT_EQ(m.frame_width, 96);
  EXPECT_EQ(m.frame_height, 72);
  EXPECT_EQ(m.train_decisions, 23485u);
  EXPECT_EQ(nlohmann::json::parse(workerManifestText(m)), nlohmann::json::parse(text));
  EXPECT_EQ(workerManifestText(m), text);
}

TEST(WayNetManifest, ExtrasAndANoneMapRoundTrip) {
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(fileText(kWayNet));
  j["config"]["mpm"] = "none";
  j["config"]["input"] = "rgb";
  j["note"] = "retrained by hand";
  const WayNetManifest m = parseWayNetManifest(j.dump(), "m.json");
  EXPECT_FALSE(m.map.has_value());
  EXPECT_EQ(m.input, WayNetInput::Rgb);
  EXPECT_EQ(nlohmann::json::parse(wayNetManifestText(m)), nlohmann::json::parse(j.dump()));
}

TEST(WayNetManifest, BadFieldsAreNamedWithTheFile) {
  const nlohmann::ordered_json waynet = nlohmann::ordered_json::parse(fileText(kWayNet));
  auto with = [&](auto edit) {
    nlohmann::ordered_json j = waynet;
    edit(j);
    return parseError(parseWayNetManifest, j.dump());
  };
  EXPECT_NE(parseError(parseWayNetManifest, "[1, 2").find("m.json"), std::string::npos);
  const std::string kind = parseError(parseWayNetManifest, fileText(kWorker));
  EXPECT_NE(kind.find("is not a WayNet model (kind 'feudalnav_worker_cl')"), std::string::npos) << kind;
  const std::string lr = with([](auto& j) { j["config"]["preset"]["lr"] = "fast"; });
  EXPECT_NE(lr.find("m.json: field 'config.preset' is malformed"), std::string::npos) << lr;
  EXPECT_NE(lr.find("lr"), std::string::npos) << lr;
  const std::string input = with([](auto& j) { j["config"]["input"] = "rgbx"; });
  EXPECT_NE(input.find("m.json: field 'config.input' is malformed: unknown waynet input 'rgbx'"), std::string::npos)
      << input;
  const std::string channels = with([](auto& j) { j["config"]["channels"] = "seven"; });
  EXPECT_NE(channels.find("m.json: field 'config.channels' is a string, expected a number"), std::string::npos)
      << channels;
  const std::string no_preset = with([](auto& j) { j["config"].erase("preset"); });
  EXPECT_NE(no_preset.find("m.json: missing field 'config.preset'"), std::string::npos) << no_preset;

  nlohmann::ordered_json worker = nlohmann::ordered_json::parse(fileText(kWorker));
  worker["config"]["frame"] = {96};
  const std::string frame = parseError(parseWorkerManifest, worker.dump());
  EXPECT_NE(frame.find("m.json: field 'config.frame' is not [width, height]"), std::string::npos) << frame;
  worker = nlohmann::ordered_json::parse(fileText(kWorker));
  worker["data"]["train_decisions"] = -3;
  const std::string decisions = parseError(parseWorkerManifest, worker.dump());
  EXPECT_NE(decisions.find("m.json: field 'data.train_decisions' = -3"), std::string::npos) << decisions;
}

}  // namespace
}  // namespace navbench::feudalnav
