// `navbench report` in a real browser: headless Chromium loads the page; its
// DOM must hold every table cell with the value computed here from the
// records, and its screenshot must show each agent's bars with the area
// their values give (eval/HtmlReport.h fixes the chart geometry).
#include "eval/HtmlReport.h"
#include "metrics/RunLog.h"

#include "eval/EvalTestData.h"
#include "support/RunCli.h"
#include "support/TestFiles.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <regex>
#include <string>

using namespace navbench;
namespace fs = std::filesystem;

namespace {

fs::path freshDir(const std::string& name) { return navbench::testing::freshTestDir("report_test", name); }

std::string chromium() {
  for (const char* c : {"/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome"})
    if (fs::exists(c)) return c;
  return {};
}

/// Two small runs (random, oracle) with trajectory pictures, and their report.
struct Fixture {
  fs::path random, oracle, report;
};

const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture x{freshDir("random"), freshDir("oracle"), freshDir("report")};
    for (const auto& [agent, dir] : {std::pair{"random", x.random}, std::pair{"oracle", x.oracle}}) {
      const auto r = navbench::testing::runCli(fmt::format(
          "eval --agent {} --episodes '{}' --scenes '{}' --out '{}' --limit 1 --threads 2 --width 32 --height 24 "
          "--progress quiet --trajectories",
          agent, navbench::testing::evalEpisodesDir().string(), navbench::testing::kEvalScenes.string(), dir.string()));
      EXPECT_EQ(r.code, 0) << r.output;
    }
    const auto r = navbench::testing::runCli(
        fmt::format("report '{}' '{}' --out '{}'", x.random.string(), x.oracle.string(), x.report.string()));
    EXPECT_EQ(r.code, 0) << r.output;
    return x;
  }();
  return f;
}

/// Success and SPL (percent) of `dir`'s records per path type and column,
/// computed here: the mean per difficulty, the average the mean of the three.
std::map<std::string, double> cellsOf(const fs::path& dir) {
  std::map<std::string, std::pair<double, int>> succ, spl;
  for (const auto& r : metrics::readRunDir(dir).records) {
    const std::string key = fmt::format("{}/{}", pathTypeName(r.path_type), difficultyName(r.difficulty));
    succ[key].first += r.success ? 100.0 : 0.0;
    spl[key].first += 100.0 * r.spl;
    ++succ[key].second;
    ++spl[key].second;
  }
  std::map<std::string, double> out;
  for (const char* p : {"straight", "curved"}) {
    for (const auto& [metric, sums] : {std::pair{"succ", &succ}, std::pair{"spl", &spl}}) {
      double sum = 0.0;
      for (const char* d : {"easy", "medium", "hard"}) {
        const auto& [total, n] = (*sums)[fmt::format("{}/{}", p, d)];
        EXPECT_GT(n, 0);
        out[fmt::format("{}/{}/{}", p, d, metric)] = total / n;
        sum += total / n;
      }
      out[fmt::format("{}/average/{}", p, metric)] = sum / 3.0;
    }
  }
  return out;
}

std::string runChromium(const std::string& args) {
  const fs::path log = freshDir("chromium.log");
  const std::string cmd = chromium() + " --headless=new --no-sandbox --disable-gpu --hide-scrollbars "
                          "--force-device-scale-factor=1 " + args + " 2>'" + log.string() + "'";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  EXPECT_EQ(pclose(p), 0) << cmd;
  return out;
}

TEST(Report, IsOneSelfContainedPage) {
  const std::string html = navbench::testing::fileBytes(fixture().report / "index.html");
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  const std::regex src(R"(src="([^"]{0,16}))");
  int pictures = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), src); it != std::sregex_iterator(); ++it, ++pictures)
    EXPECT_EQ((*it)[1].str().rfind("data:image/png", 0), 0u) << (*it)[1];
  EXPECT_GE(pictures, 12);  // best and worst (or random) of 6 splits, 2 runs, each with its picture
  for (const char* part : {"Table 1", "FeudalNav (paper)", "Path length over shortest length", "best", "Provenance",
                           "revision", "config.yaml", "Where episodes failed", "recognition_miss"})
    EXPECT_NE(html.find(part), std::string::npos) << part;
}

TEST(Report, EachFailureBarFillsItsWidthAndTheSuccessSegmentIsTheSuccessRate) {
  // One figure per agent (random, then oracle), a bar per split: its
  // segments add up to 400 px, and the first, success, is the split's
  // success rate counted from the records here, times 400.
  const std::string html = navbench::testing::fileBytes(fixture().report / "index.html");
  const std::string marker = "<figure class=\"failures\">";
  const std::regex rect(R"re(<rect class="fail" x="(\d+)" y="(\d+)" width="(\d+)"[^>]*><title>([^:<]+): (\w+) )re");
  size_t at = 0;
  for (const fs::path& run : {fixture().random, fixture().oracle}) {
    at = html.find(marker, at);
    ASSERT_NE(at, std::string::npos) << run;
    const size_t end = html.find("</figure>", at);
    const std::string figure = html.substr(at, end - at);
    at = end;
    std::map<std::string, int> width, success_px;  // by the bar's label
    for (auto it = std::sregex_iterator(figure.begin(), figure.end(), rect); it != std::sregex_iterator(); ++it) {
      width[(*it)[4].str()] += std::stoi((*it)[3].str());
      if ((*it)[5].str() == "success") success_px[(*it)[4].str()] = std::stoi((*it)[3].str());
    }
    EXPECT_EQ(width.size(), 7u) << run;  // six splits and their mean
    for (const auto& [bar, w] : width) EXPECT_NEAR(w, 400, 1) << bar;
    std::map<std::string, std::pair<int, int>> counted;  // "straight easy" -> (successes, episodes)
    for (const auto& r : metrics::readRunDir(run).records) {
      auto& c = counted[fmt::format("{} {}", pathTypeName(r.path_type), difficultyName(r.difficulty))];
      c.first += r.success ? 1 : 0;
      ++c.second;
    }
    for (const auto& [split, c] : counted) {
      const std::string label = fmt::format("{} ({})", split, c.second);
      EXPECT_TRUE(width.count(label)) << label;
      const int expected = static_cast<int>(std::lround(400.0 * c.first / c.second));
      EXPECT_EQ(success_px.count(label) ? success_px.at(label) : 0, expected) << run << " " << label;
    }
  }
}

TEST(Report, ChromiumRendersEveryTableCellWithTheRecordsValues) {
  if (chromium().empty()) GTEST_SKIP() << "Chromium is not installed (scripts/install-deps.sh installs it)";
  const std::string dom = runChromium("--dump-dom 'file://" + (fixture().report / "index.html").string() + "'");
  ASSERT_NE(dom.find("<table class=\"results\">"), std::string::npos) << dom.substr(0, 400);
  int checked = 0;
  // The oracle reads ground truth: its row is marked with a double dagger.
  for (const auto& [agent, dir] : {std::pair{"random", fixture().random}, std::pair{"oracle \u2021", fixture().oracle}}) {
    for (const auto& [key, value] : cellsOf(dir)) {
      const auto a = key.find('/'), b = key.rfind('/');
      const std::string cell = fmt::format(
          "<td data-agent=\"{}\" data-path=\"{}\" data-column=\"{}\" data-metric=\"{}\">{:.1f}</td>", agent,
          key.substr(0, a), key.substr(a + 1, b - a - 1), key.substr(b + 1), std::round(value * 10.0) / 10.0);
      EXPECT_NE(dom.find(cell), std::string::npos) << cell;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 32);
}

TEST(Report, ChromiumDrawsEachAgentsBarsWithTheAreaOfItsValues) {
  if (chromium().empty()) GTEST_SKIP() << "Chromium is not installed (scripts/install-deps.sh installs it)";
  const int height = eval::chartsHeight(2);
  const fs::path shot = freshDir("shot.png");
  runChromium(fmt::format("--window-size={},{} --screenshot='{}' 'file://{}'", eval::kChartsWidth, height + 200,
                          shot.string(), (fixture().report / "index.html").string()));
  const cv::Mat image = cv::imread(shot.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty()) << shot;
  const cv::Mat charts = image(cv::Rect(0, 0, eval::kChartsWidth, height));
  int index = 0;
  for (const fs::path& dir : {fixture().random, fixture().oracle}) {
    const auto c = eval::chartColour(index++);
    long expected = eval::kSwatch * eval::kSwatch;  // the legend's swatch
    int bars = 0;
    for (const auto& [key, value] : cellsOf(dir)) {
      expected += eval::kBarWidth * std::lround(value * eval::kPxPerPercent);
      bars += value > 0.0 ? 1 : 0;
    }
    long seen = 0;
    for (int y = 0; y < charts.rows; ++y)
      for (int x = 0; x < charts.cols; ++x) {
        const cv::Vec3b& p = charts.at<cv::Vec3b>(y, x);
        seen += p[2] == c[0] && p[1] == c[1] && p[0] == c[2] ? 1 : 0;
      }
    // One pixel row per bar of slack (a value on a rounding edge).
    EXPECT_NEAR(static_cast<double>(seen), static_cast<double>(expected), eval::kBarWidth * bars + 1.0) << dir;
    if (dir == fixture().oracle) {
      EXPECT_GT(expected, 40 * eval::kBarWidth * 16);  // the oracle's bars are tall
    }
  }
}

TEST(Report, BadRunDirectoriesAreNamed) {
  const fs::path empty = freshDir("empty");
  fs::create_directories(empty);
  const auto r = navbench::testing::runCli(fmt::format("report '{}' --out '{}'", empty.string(), freshDir("x").string()));
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find(empty.string()), std::string::npos) << r.output;
  const auto missing = navbench::testing::runCli(fmt::format("report /no/such/run --out '{}'", freshDir("y").string()));
  EXPECT_NE(missing.code, 0);
  EXPECT_NE(missing.output.find("/no/such/run"), std::string::npos) << missing.output;
}

}  // namespace
