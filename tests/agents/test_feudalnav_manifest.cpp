// FeudalNav's manifest type (the only code that knows model.json's keys) and
// the module labels its agent gives Table 2.
#include "agents/feudalnav/FeudalNavAgent.h"
#include "agents/feudalnav/FeudalNavManifest.h"
#include "core/Error.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>
#include <string>

namespace navbench::feudalnav {
namespace {

std::string shippedText() {
  std::ifstream in(NAVBENCH_SOURCE_DIR "/models/feudalnav-cpu/model.json", std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(FeudalNavManifest, TheShippedManifestRoundTrips) {
  const std::string text = shippedText();
  ASSERT_FALSE(text.empty());
  const FeudalNavManifest m = parseFeudalNavManifest(text, "model.json");
  EXPECT_EQ(m.preset, "cpu");
  EXPECT_EQ(m.hlm, "hlm");
  EXPECT_EQ(m.worker, "worker-cl");
  EXPECT_TRUE(m.waynets.contains("waynet-H-rgbd-m"));
  EXPECT_EQ(m.held_out_homes.size(), 5u);
  EXPECT_TRUE(m.extras.contains("goal_recalibrated"));  // a hand-written note is kept
  // Written back, it is the same document, key for key and value for value.
  EXPECT_EQ(nlohmann::json::parse(feudalNavManifestText(m)), nlohmann::json::parse(text));
  const FeudalNavManifest again = parseFeudalNavManifest(feudalNavManifestText(m), "again");
  EXPECT_EQ(feudalNavManifestText(again), feudalNavManifestText(m));
}

TEST(FeudalNavManifest, ANewManifestRoundTrips) {
  FeudalNavManifest m;
  m.preset = "quick";
  m.goal.alpha_m = 0.42;
  m.goal.psi = 0.2;
  m.goal.pose_stop_m = 0.8;
  m.demos = "quick";
  m.held_out_homes = {"train_009.glb"};
  m.waynets["waynet-H-rgbd-m"] = {{"pixel_error_640x480", 12.5}};
  const FeudalNavManifest back = parseFeudalNavManifest(feudalNavManifestText(m), "new");
  EXPECT_EQ(back.preset, "quick");
  EXPECT_DOUBLE_EQ(back.goal.alpha_m, 0.42);
  EXPECT_DOUBLE_EQ(back.goal.psi, 0.2);
  EXPECT_DOUBLE_EQ(back.goal.pose_stop_m, 0.8);  // written when set (the shipped manifest has none: the test above)
  EXPECT_EQ(back.held_out_homes, m.held_out_homes);
  EXPECT_EQ(back.waynets, m.waynets);
  EXPECT_EQ(feudalNavManifestText(back), feudalNavManifestText(m));
}

TEST(FeudalNavManifest, BadManifestsAreNamedErrors) {
  const auto error = [](const std::string& text) {
    try {
      parseFeudalNavManifest(text, "m.json");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error("{").find("m.json"), std::string::npos);
  EXPECT_NE(error(R"({"kind": "bc_gru", "format": 1})").find("is not a FeudalNav model"), std::string::npos);
  EXPECT_NE(error(R"({"kind": "feudalnav", "format": 1e300})").find("format"), std::string::npos);
  const std::string no_hlm = error(R"({"kind": "feudalnav", "format": 1, "worker": "w", "goal": {}})");
  EXPECT_NE(no_hlm.find("missing field 'hlm'"), std::string::npos) << no_hlm;
  const std::string hlm_number = error(R"({"kind": "feudalnav", "format": 1, "hlm": 3, "worker": "w", "goal": {}})");
  EXPECT_NE(hlm_number.find("'hlm' is a number"), std::string::npos) << hlm_number;
}

TEST(FeudalNavTableColumns, AreThePapersLabelsOfTheModules) {
  using Map = std::map<std::string, std::string>;
  EXPECT_EQ(feudalNavTableColumns({{"mpm", "H"}, {"waynet", "rgbd-m"}, {"worker", "cl"}}),
            (Map{{"mpm", "H"}, {"waynet", "RGBD-M"}, {"llw", "Cl"}}));
  EXPECT_EQ(feudalNavTableColumns({{"mpm", "none"}, {"waynet", "3rgbd"}, {"worker", "det"}}),
            (Map{{"mpm", "-"}, {"waynet", "3 RGBD"}, {"llw", "Det"}}));
  EXPECT_EQ(feudalNavTableColumns({{"mpm", "c"}, {"waynet", "3RGBD-M"}, {"worker", "Det"}}),
            (Map{{"mpm", "C"}, {"waynet", "3 RGBD-M"}, {"llw", "Det"}}));
  EXPECT_EQ(feudalNavTableColumns({{"seed", "0"}}), Map{});
  try {
    feudalNavTableColumns({{"mpm", "Q"}});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("mpm 'Q' is not one of none, C, A, H"), std::string::npos) << e.what();
  }
  // The registered agent labels its resolved options so.
  const agents::AgentInfo info = describeFeudalNavAgent({}, "model.json");
  ASSERT_TRUE(static_cast<bool>(info.table_columns));
  EXPECT_EQ(info.table_columns({{"mpm", "A"}, {"waynet", "rgbd-m"}, {"worker", "det"}}).at("mpm"), "A");
  EXPECT_EQ(info.model_kind, "feudalnav");
}

}  // namespace
}  // namespace navbench::feudalnav
