// The soak benchmark: the memory slope against hand-computed fits, and
// `navbench bench soak` on the quick data (its episodes cycled).
#include "core/Error.h"
#include "core/ProcessMemory.h"
#include "eval/EvalTestData.h"
#include "eval/Soak.h"
#include "support/RunCli.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <string>
#include <vector>

using navbench::eval::RssSample;
using navbench::eval::rssSlopePer1000;
using navbench::eval::rssSlopeStdErrPer1000;

TEST(Soak, SlopeIsTheLeastSquaresFitPerThousandEpisodes) {
  // From episode 100 on: x = 100..400, y = 100..103 MiB. mean x 250, mean y
  // 101.5; sum dx*dy = 225 + 25 + 25 + 225 = 500; sum dx^2 = 50,000; slope
  // 0.01 MiB an episode = 10 MiB per 1,000. The warm-up sample at 0 (50 MiB)
  // is left out.
  const std::vector<RssSample> s = {{0, 50}, {100, 100}, {200, 101}, {300, 102}, {400, 103}};
  EXPECT_DOUBLE_EQ(rssSlopePer1000(s, 100), 10.0);
  // Flat memory with noise on it: y - 200 = (0, +1, -1, 0) at x = 0, 1000,
  // 2000, 3000: sum dx*dy = (-500)(1) + (500)(-1) = -1000; sum dx^2 =
  // 2 (1500^2 + 500^2) = 5e6 -> -2e-4 MiB an episode = -0.2 per 1,000.
  const std::vector<RssSample> flat = {{0, 200}, {1000, 201}, {2000, 199}, {3000, 200}};
  EXPECT_NEAR(rssSlopePer1000(flat, 0), -0.2, 1e-12);
  // Its standard error: y = (0, 1, 3) at x = 0, 1000, 2000 fits slope 1.5
  // per 1,000 with residuals (1/6, -1/3, 1/6): SSR 1/6, s^2 = SSR / (3 - 2),
  // Sxx 2e6, SE = sqrt(s^2 / Sxx) = 2.8868e-4 an episode = 0.28868 per 1,000.
  const std::vector<RssSample> three = {{0, 0}, {1000, 1}, {2000, 3}};
  EXPECT_NEAR(rssSlopePer1000(three, 0), 1.5, 1e-12);
  EXPECT_NEAR(rssSlopeStdErrPer1000(three, 0), 1000.0 * std::sqrt((1.0 / 6.0) / 2e6), 1e-9);
  EXPECT_TRUE(std::isnan(rssSlopeStdErrPer1000({{0, 0}, {1000, 1}}, 0)));  // two points: no residual left
}

TEST(Soak, SlopeNeedsTwoSamplesAtTwoEpisodeCounts) {
  EXPECT_THROW(rssSlopePer1000({{0, 1}, {10, 2}}, 5), navbench::Error);
  EXPECT_THROW(rssSlopePer1000({{10, 1}, {10, 2}}, 0), navbench::Error);
}

TEST(Soak, ResidentMemoryGrowsWithWhatIsTouched) {
  const uint64_t before = navbench::residentBytes();
  ASSERT_GT(before, 0u);
  std::vector<char> block(64 << 20);  // 64 MiB, every page written through volatile (not optimised away)
  volatile char* bytes = block.data();
  for (size_t i = 0; i < block.size(); i += 4096) bytes[i] = 1;
  const uint64_t after = navbench::residentBytes();
  EXPECT_GE(after, before + (60ull << 20));
}

TEST(SoakCli, CyclesTheQuickEpisodesAndReportsTheSlope) {
  const auto r = navbench::testing::runCli(
      "bench soak --agent random --preset quick --scene-count 3 --data " + navbench::testing::kEvalData.string() +
          " --limit 3 --episodes 40 --sample-every 5 --max-steps 20 --render --width 32 --height 24 --threads 2 --json",
      /*with_stderr=*/false);
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j.at("episodes").get<int>(), 40);
  EXPECT_EQ(j.at("unique_episodes").get<int>(), 18);  // --limit 3 a split, cycled
  EXPECT_EQ(j.at("steps").get<int>(), 40 * 20);        // the random agent never stops: every episode times out
  EXPECT_EQ(j.at("warmup_episodes").get<int>(), 4);
  ASSERT_EQ(j.at("rss_samples").size(), 9u);  // at 0, 5, ..., 40
  EXPECT_EQ(j.at("rss_samples")[8][0].get<int>(), 40);
  EXPECT_GT(j.at("rss_start_mb").get<double>(), 0.0);
  EXPECT_GE(j.at("rss_peak_mb").get<double>(), j.at("rss_end_mb").get<double>());
  EXPECT_TRUE(std::isfinite(j.at("rss_slope_mb_per_1000_episodes").get<double>()));
  // Passes of 18, 18 and 4 episodes; the slope is fitted to what stays between them.
  ASSERT_EQ(j.at("rss_between_passes").size(), 3u);
  EXPECT_EQ(j.at("rss_between_passes")[1][0].get<int>(), 36);
  EXPECT_EQ(j.at("slope_fitted_to"), "rss_between_passes");
  EXPECT_DOUBLE_EQ(j.at("rss_end_mb").get<double>(), j.at("rss_between_passes")[2][1].get<double>());
  EXPECT_TRUE(j.at("rendering").get<bool>());
}

TEST(SoakCli, BadRequestsAreNamed) {
  const std::string data = " --preset quick --scene-count 3 --data " + navbench::testing::kEvalData.string();
  auto r = navbench::testing::runCli("bench soak --agent random --episodes 5 --sample-every 5" + data);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("no room for 2 samples"), std::string::npos) << r.output;
  r = navbench::testing::runCli("bench soak --agent random --max-steps 0" + data);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("--max-steps"), std::string::npos) << r.output;
}
