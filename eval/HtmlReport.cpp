#include "eval/HtmlReport.h"

#include "eval/RunDirectory.h"
#include "core/Error.h"
#include "core/Hash.h"
#include "metrics/Aggregate.h"
#include "metrics/PaperResults.h"
#include "metrics/Failures.h"
#include "metrics/RunLog.h"
#include "metrics/Table.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace navbench::eval {

namespace fs = std::filesystem;
using metrics::htmlEscape;

namespace {

constexpr int kLegendRowHeight = 24;
constexpr int kLegendPerRow = 6;
constexpr int kChartHeight = 250;    // title 24 + plot 200 + labels 26
constexpr int kPlotTop = 24;
constexpr int kGroupGap = 24;
constexpr int kBarStep = kBarWidth + 2;
constexpr int kAxisWidth = 40;
constexpr int kMaxTwoColumnAgents = 6;  // wider groups stack the charts in one column
constexpr const char* kColumnTitles[] = {"Easy", "Medium", "Hard", "Average"};

/// One measured row of the report: an agent of a run, its records.
struct Agent {
  std::string label;  // as the table prints it (dagger for pose)
  std::string dir;
  metrics::TableRow row;
  std::vector<metrics::EpisodeResult> records;
};

/// A run directory as read.
struct Run {
  std::string dir;
  bool has_config = false;
  RunConfig config;
  std::string config_text;
  nlohmann::json provenance;
};

std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("cannot read '{}'", path.string());
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string base64(const std::string& bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const uint32_t a = static_cast<unsigned char>(bytes[i]);
    const uint32_t b = i + 1 < bytes.size() ? static_cast<unsigned char>(bytes[i + 1]) : 0;
    const uint32_t c = i + 2 < bytes.size() ? static_cast<unsigned char>(bytes[i + 2]) : 0;
    const uint32_t v = (a << 16) | (b << 8) | c;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kAlphabet[v & 63] : '=';
  }
  return out;
}

std::string rgb(const std::array<int, 3>& c) { return fmt::format("#{:02x}{:02x}{:02x}", c[0], c[1], c[2]); }

/// The histograms' shade of an agent's colour: halfway to white, so the
/// charts' exact colours appear in the charts block only.
std::string lighter(const std::array<int, 3>& c) {
  return rgb({(c[0] + 255 + 1) / 2, (c[1] + 255 + 1) / 2, (c[2] + 255 + 1) / 2});
}

bool twoColumns(int agents) { return agents <= kMaxTwoColumnAgents; }

int legendHeight(int agents) { return ((agents + kLegendPerRow - 1) / kLegendPerRow) * kLegendRowHeight; }

std::string chartSvg(const std::vector<Agent>& agents, PathType p, bool spl, int width) {
  const int n = static_cast<int>(agents.size());
  std::string out = fmt::format(
      "<svg class=\"chart\" width=\"{}\" height=\"{}\" shape-rendering=\"crispEdges\" font-family=\"sans-serif\" "
      "font-size=\"12\">",
      width, kChartHeight);
  out += fmt::format("<text x=\"{}\" y=\"16\" font-size=\"14\" font-weight=\"bold\">{} {} (%)</text>", kAxisWidth,
                     p == PathType::Straight ? "Straight" : "Curved", spl ? "SPL" : "Success");
  const int bottom = kPlotTop + static_cast<int>(std::lround(100 * kPxPerPercent));
  for (int tick = 0; tick <= 100; tick += 25) {
    const int y = bottom - static_cast<int>(std::lround(tick * kPxPerPercent));
    out += fmt::format("<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"#dddddd\"/>", kAxisWidth, y, width - 4, y);
    out += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"end\">{}</text>", kAxisWidth - 4, y + 4, tick);
  }
  // Groups spread over the chart's width, at least kGroupGap apart.
  const int group = n * kBarStep + std::max(kGroupGap, (width - kAxisWidth - 16 - 4 * n * kBarStep) / 4);
  for (int g = 0; g < 4; ++g) {
    const int x0 = kAxisWidth + 8 + g * group;
    out += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>", x0 + n * kBarStep / 2, bottom + 18,
                       kColumnTitles[g]);
    for (int k = 0; k < n; ++k) {
      const metrics::Cell& cell = agents[static_cast<size_t>(k)].row.at(p, metrics::kColumns[g]);
      const double v = spl ? cell.spl : cell.success;
      if (cell.empty() || std::isnan(v)) continue;
      const int h = static_cast<int>(std::lround(v * kPxPerPercent));
      if (h <= 0) continue;
      out += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{}\"><title>{}: {}</title></rect>",
                         x0 + k * kBarStep, bottom - h, kBarWidth, h, rgb(chartColour(k)),
                         htmlEscape(agents[static_cast<size_t>(k)].label), metrics::formatPercent(v));
    }
  }
  return out + "</svg>";
}

std::string chartsBlock(const std::vector<Agent>& agents) {
  const int n = static_cast<int>(agents.size());
  std::string out = fmt::format(
      "<section id=\"charts\" style=\"position:absolute;left:0;top:0;width:{}px;height:{}px;overflow:hidden\">",
      kChartsWidth, chartsHeight(n));
  out += fmt::format("<svg width=\"{}\" height=\"{}\" shape-rendering=\"crispEdges\" font-family=\"sans-serif\" font-size=\"12\">",
                     kChartsWidth, legendHeight(n));
  for (int k = 0; k < n; ++k) {
    const int x = 8 + (k % kLegendPerRow) * (kChartsWidth / kLegendPerRow), y = (k / kLegendPerRow) * kLegendRowHeight + 6;
    out += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{}\"/>", x, y, kSwatch, kSwatch,
                       rgb(chartColour(k)));
    out += fmt::format("<text x=\"{}\" y=\"{}\">{}</text>", x + kSwatch + 4, y + 11, htmlEscape(agents[static_cast<size_t>(k)].label));
  }
  out += "</svg><br>";
  const int width = twoColumns(n) ? kChartsWidth / 2 : kChartsWidth;
  for (PathType p : kPathTypes)
    for (bool spl : {false, true}) out += chartSvg(agents, p, spl, width);
  return out + "</section>\n";
}

std::string histogramSvg(const Agent& a, int index) {
  // Path length over shortest length of every episode run (invalid ones
  // aside): [0, 1) are stops inside the radius, then bins of 0.25 to 5.
  constexpr int kBins = 18, kBarW = 16, kH = 100;
  std::array<int, kBins + 1> counts{};  // the last: >= 5
  int total = 0;
  for (const metrics::EpisodeResult& r : a.records) {
    if (r.termination == metrics::Termination::InvalidEpisode || !(r.length_shortest > 0.0)) continue;
    const double ratio = r.path_length / r.length_shortest;
    const int bin = ratio < 1.0 ? 0 : std::min(kBins, 1 + static_cast<int>((ratio - 1.0) / 0.25));
    ++counts[static_cast<size_t>(bin)];
    ++total;
  }
  const int most = std::max(1, *std::max_element(counts.begin(), counts.end()));
  std::string out = fmt::format(
      "<figure class=\"hist\"><svg width=\"{}\" height=\"{}\" font-family=\"sans-serif\" font-size=\"10\">",
      (kBins + 1) * kBarW + 20, kH + 30);
  for (int b = 0; b <= kBins; ++b) {
    const int h = counts[static_cast<size_t>(b)] * kH / most;
    out += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{}\"><title>{}: {}</title></rect>",
                       10 + b * kBarW, 10 + kH - h, kBarW - 2, h, lighter(chartColour(index)),
                       b == 0 ? std::string("< 1") : b == kBins ? std::string(">= 5") : fmt::format("{:.2f}-{:.2f}", 1.0 + (b - 1) * 0.25, 1.0 + b * 0.25),
                       counts[static_cast<size_t>(b)]);
  }
  for (int tick = 1; tick <= 5; ++tick)
    out += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>", 10 + (1 + (tick - 1) * 4) * kBarW,
                       kH + 24, tick);
  return out + fmt::format("</svg><figcaption>{}: path / shortest over {} episodes</figcaption></figure>\n",
                           htmlEscape(a.label), total);
}

// Failure classes (metrics/Failures.h), ColorBrewer's Set2: none is a chart colour.
constexpr std::array<std::array<int, 3>, metrics::kFailureClassCount> kFailureColours = {
    {{102, 194, 165}, {252, 141, 98}, {141, 160, 203}, {231, 138, 195}, {166, 216, 84}, {255, 217, 47}}};
constexpr int kFailureBarWidth = 400;  // px for 100%

/// One agent's failure classes: a stacked bar per split and the mean of the
/// splits, each segment lround(fraction * kFailureBarWidth) px wide; a note
/// instead for records that predate failure accounting.
std::string failureBars(const Agent& a) {
  std::vector<metrics::FailureBreakdown> b;
  try {
    b = metrics::failureBreakdowns(a.records);
  } catch (const Error& e) {
    return fmt::format("<p>{}: not classed ({})</p>\n", htmlEscape(a.label), htmlEscape(e.what()));
  }
  struct Bar {
    std::string label;
    std::array<double, metrics::kFailureClassCount> f{};
  };
  std::vector<Bar> bars;
  for (size_t s = 0; s < b[0].splits.size(); ++s) {
    const metrics::FailureCounts& c = b[0].splits[s];
    if (c.total == 0) continue;
    Bar bar{fmt::format("{} {} ({})", pathTypeName(kPathTypes[s / 3]), difficultyName(kDifficulties[s % 3]), c.total), {}};
    for (size_t k = 0; k < bar.f.size(); ++k) bar.f[k] = c.fraction(metrics::kFailureClasses[k]);
    bars.push_back(bar);
  }
  Bar mean{"mean of splits", {}};
  for (size_t k = 0; k < mean.f.size(); ++k) mean.f[k] = b[0].meanFraction(metrics::kFailureClasses[k], PathType::Straight, true);
  bars.push_back(mean);
  constexpr int kRow = 18, kLabel = 150;
  std::string out = fmt::format("<figure class=\"failures\"><svg width=\"{}\" height=\"{}\" shape-rendering=\"crispEdges\" "
                                "font-family=\"sans-serif\" font-size=\"11\">",
                                kLabel + kFailureBarWidth + 10, static_cast<int>(bars.size()) * kRow + 4);
  for (size_t i = 0; i < bars.size(); ++i) {
    const int y = 2 + static_cast<int>(i) * kRow;
    out += fmt::format("<text x=\"0\" y=\"{}\">{}</text>", y + 12, htmlEscape(bars[i].label));
    double at = 0.0;
    for (size_t k = 0; k < bars[i].f.size(); ++k) {
      const int x0 = static_cast<int>(std::lround(at * kFailureBarWidth));
      at += bars[i].f[k];
      const int w = static_cast<int>(std::lround(at * kFailureBarWidth)) - x0;
      if (w <= 0) continue;
      out += fmt::format("<rect class=\"fail\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{}\"><title>{}: {} {:.1f}%</title></rect>",
                         kLabel + x0, y, w, kRow - 4, rgb(kFailureColours[k]), htmlEscape(bars[i].label),
                         metrics::failureClassName(metrics::kFailureClasses[k]), 100.0 * bars[i].f[k]);
    }
  }
  return out + fmt::format("</svg><figcaption>{}</figcaption></figure>\n", htmlEscape(a.label));
}

/// The classes' colours, once above the bars.
std::string failureLegend() {
  std::string out = "<p class=\"legend\">";
  for (size_t k = 0; k < metrics::kFailureClassCount; ++k)
    out += fmt::format("<span style=\"background:{};padding:0 6px;margin-right:8px\">{}</span>", rgb(kFailureColours[k]),
                       metrics::failureClassName(metrics::kFailureClasses[k]));
  return out + "</p>\n";
}

std::string recordTable(const metrics::EpisodeResult& r) {
  return fmt::format(
      "<table class=\"record\"><tr><td>episode</td><td>{} ({})</td></tr><tr><td>end</td><td>{}</td></tr>"
      "<tr><td>SPL</td><td>{:.3f}</td></tr><tr><td>steps</td><td>{}</td></tr><tr><td>path / shortest</td>"
      "<td>{:.2f} / {:.2f} m</td></tr><tr><td>final distance</td><td>{:.2f} m</td></tr><tr><td>collisions</td><td>{}</td></tr></table>",
      htmlEscape(r.episode_id), htmlEscape(r.scene_id), metrics::terminationName(r.termination), r.spl, r.steps,
      r.path_length, r.length_shortest, r.final_distance_to_goal, r.collisions);
}

/// Best (highest SPL among successes, else the nearest stop), worst (the
/// failure that ended farthest away, else the lowest SPL) and a random
/// other episode (seeded by the split's name) of one split.
std::vector<std::pair<std::string, const metrics::EpisodeResult*>> picks(std::vector<const metrics::EpisodeResult*> rs,
                                                                         const std::string& split) {
  std::vector<std::pair<std::string, const metrics::EpisodeResult*>> out;
  if (rs.empty()) return out;
  std::sort(rs.begin(), rs.end(), [](const auto* a, const auto* b) { return a->episode_id < b->episode_id; });
  const auto score = [](const metrics::EpisodeResult* r) {
    return r->success ? 1.0 + r->spl : -(std::isfinite(r->final_distance_to_goal) ? r->final_distance_to_goal : 1e9);
  };
  const auto best = *std::max_element(rs.begin(), rs.end(), [&](auto a, auto b) { return score(a) < score(b); });
  const auto worst = *std::min_element(rs.begin(), rs.end(), [&](auto a, auto b) { return score(a) < score(b); });
  out.push_back({"best", best});
  if (worst != best) out.push_back({"worst", worst});
  std::vector<const metrics::EpisodeResult*> rest;
  for (const auto* r : rs)
    if (r != best && r != worst) rest.push_back(r);
  if (!rest.empty()) out.push_back({"random", rest[fnv1a(split) % rest.size()]});
  return out;
}

std::string gallery(const Agent& a) {
  std::string out = fmt::format("<h3>{}</h3>\n", htmlEscape(a.label));
  const fs::path pictures = fs::path(a.dir) / "trajectories";
  const bool have = fs::is_directory(pictures);
  if (!have)
    out += "<p class=\"note\">No trajectory pictures in this run: rerun it with <code>navbench eval --trajectories</code> "
           "(or <code>reproduce --trajectories</code>) to see them here.</p>\n";
  for (PathType p : kPathTypes)
    for (Difficulty d : kDifficulties) {
      std::vector<const metrics::EpisodeResult*> rs;
      for (const auto& r : a.records)
        if (r.path_type == p && r.difficulty == d && r.termination != metrics::Termination::InvalidEpisode) rs.push_back(&r);
      const std::string split = fmt::format("{}_{}", pathTypeName(p), difficultyName(d));
      const auto chosen = picks(rs, a.label + "/" + split);
      if (chosen.empty()) continue;
      out += fmt::format("<div class=\"split\"><h4>{} {}</h4>", pathTypeName(p), difficultyName(d));
      for (const auto& [what, r] : chosen) {
        out += fmt::format("<figure class=\"episode\"><figcaption><b>{}</b></figcaption>", what);
        std::string id = r->episode_id;
        for (char& c : id)
          if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_')) c = '_';
        const fs::path png = pictures / split / (id + ".png");
        if (have && fs::is_regular_file(png))
          out += "<img alt=\"trajectory\" src=\"data:image/png;base64," + base64(readText(png)) + "\">";
        out += recordTable(*r) + "</figure>";
      }
      out += "</div>\n";
    }
  return out;
}

std::string provenanceBlock(const Run& run) {
  std::string out = fmt::format("<h3>{}</h3>\n<table class=\"provenance\">", htmlEscape(run.dir));
  const auto row = [&](const std::string& key, const std::string& value) {
    out += "<tr><td>" + htmlEscape(key) + "</td><td>" + htmlEscape(value) + "</td></tr>";
  };
  const nlohmann::json& p = run.provenance;
  const auto text = [&](const char* key) {
    if (!p.contains(key)) return std::string("-");
    return p[key].is_string() ? p[key].get<std::string>() : p[key].dump();
  };
  if (run.has_config) row("agent", run.config.agent);
  if (!p.is_null()) {
    row("revision", text("git_revision") + (p.value("git_dirty", false) ? " (uncommitted changes)" : ""));
    row("started", text("started_utc"));
    row("machine", fmt::format("{}, {}, {} cores", text("host"), text("cpu_model"), text("cpu_cores")));
    row("renderer", text("renderer"));
    row("threads x batch", text("threads") + " x " + text("batch"));
    if (p.contains("model_files"))
      for (const auto& m : p["model_files"])
        row("model", m.value("path", std::string("?")) + "  fnv1a64 " + m.value("fnv1a64", std::string("?")));
    if (p.contains("resumed_sessions")) row("resumed sessions", std::to_string(p["resumed_sessions"].size()));
    if (p.contains("command_line")) {
      std::string cmd;
      for (const auto& a : p["command_line"]) cmd += (cmd.empty() ? "" : " ") + a.get<std::string>();
      row("command", cmd);
    }
  } else {
    row("provenance", "none (no provenance.json)");
  }
  out += "</table>\n";
  if (!run.config_text.empty()) out += "<details><summary>config.yaml</summary><pre>" + htmlEscape(run.config_text) + "</pre></details>\n";
  return out;
}

constexpr const char* kStyle = R"(body{font-family:sans-serif;margin:0;color:#111;background:#fff}
main{padding:0 12px 40px 12px}
table.results{border-collapse:collapse;font-size:13px;margin:8px 0}
table.results td,table.results th{border:1px solid #ccc;padding:2px 6px;text-align:right}
table.results td.agent{text-align:left}
table.results tr.block th{text-align:left;background:#f3f3f3}
table.results tr.paper{color:#555;font-style:italic}
figure{display:inline-block;vertical-align:top;margin:4px 8px}
figure.episode img{display:block;max-width:320px}
table.record,table.provenance{font-size:12px;border-collapse:collapse}
table.record td,table.provenance td{padding:1px 6px;border-bottom:1px solid #eee}
div.split{margin:4px 0;border-top:1px solid #ddd}
p.note{color:#555}
)";

}  // namespace

int chartsHeight(int agents) {
  const int charts = twoColumns(agents) ? 2 : 4;
  return legendHeight(agents) + 8 + charts * (kChartHeight + 4);
}

std::array<int, 3> chartColour(int index) {
  // Tableau's ten, the grey replaced (text antialiasing makes greys).
  static constexpr std::array<std::array<int, 3>, 10> kTen = {{{31, 119, 180},
                                                               {255, 127, 14},
                                                               {44, 160, 44},
                                                               {214, 39, 40},
                                                               {148, 103, 189},
                                                               {140, 86, 75},
                                                               {227, 119, 194},
                                                               {97, 61, 193},
                                                               {188, 189, 34},
                                                               {23, 190, 207}}};
  if (index < 10) return kTen[static_cast<size_t>(index)];
  // Beyond ten: hues by the golden angle, full saturation, mid value.
  const double h = std::fmod(index * 137.508, 360.0) / 60.0;
  const double x = 1.0 - std::abs(std::fmod(h, 2.0) - 1.0);
  std::array<double, 3> c{};
  switch (static_cast<int>(h)) {
    case 0: c = {1, x, 0}; break;
    case 1: c = {x, 1, 0}; break;
    case 2: c = {0, 1, x}; break;
    case 3: c = {0, x, 1}; break;
    case 4: c = {x, 0, 1}; break;
    default: c = {1, 0, x}; break;
  }
  return {static_cast<int>(40 + 170 * c[0]), static_cast<int>(40 + 170 * c[1]) + 1, static_cast<int>(40 + 170 * c[2]) + 2};
}

std::string htmlReport(const ReportRequest& request) {
  if (request.run_dirs.empty()) fail("report: no run directories given");
  std::vector<Run> runs;
  std::vector<Agent> agents;
  for (const std::string& dir : request.run_dirs) {
    if (!fs::is_directory(dir)) fail("report: '{}' is not a run directory", dir);
    Run run;
    run.dir = dir;
    const metrics::RunLogContents log = metrics::readRunDir(dir);
    if (log.records.empty()) fail("report: '{}' holds no episode records", log.file.string());
    if (fs::exists(fs::path(dir) / kRunConfigFileName)) {
      run.has_config = true;
      run.config = readRunConfig(dir);
      run.config_text = readText(fs::path(dir) / kRunConfigFileName);
    }
    const fs::path prov = fs::path(dir) / "provenance.json";
    if (fs::exists(prov)) {
      try {
        run.provenance = nlohmann::json::parse(readText(prov));
      } catch (const nlohmann::json::exception& e) {
        fail("report: '{}' is not valid JSON: {}", prov.string(), e.what());
      }
    }
    for (metrics::TableRow& row : metrics::aggregate(log.records)) {
      Agent a;
      a.dir = dir;
      for (const auto& r : log.records)
        if (r.agent == row.agent) a.records.push_back(r);
      if (run.has_config) row.agent = rowLabel(row.agent, run.config);
      a.label = row.agent;
      a.row = std::move(row);
      agents.push_back(std::move(a));
    }
    runs.push_back(std::move(run));
  }

  std::string out = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" +
                    htmlEscape(request.title) + "</title><style>" + kStyle + "</style></head><body>\n";
  out += chartsBlock(agents);
  out += fmt::format("<main style=\"padding-top:{}px\">\n<h1>{}</h1>\n", chartsHeight(static_cast<int>(agents.size())) + 8,
                     htmlEscape(request.title));
  size_t episodes = 0;
  for (const Agent& a : agents) episodes += a.records.size();
  out += fmt::format("<p>{} run(s), {} agent(s), {} episode records. Success and SPL in percent under the NRNS protocol "
                     "(STOP within 1 m; SPL = S l / max(l, p)); the paper's published rows in italics.</p>\n",
                     runs.size(), agents.size(), episodes);

  out += "<h2>Table 1</h2>\n";
  std::vector<metrics::TableRow> rows;
  for (const Agent& a : agents) rows.push_back(a.row);
  for (auto& r : metrics::paperTableRows(1)) rows.push_back(std::move(r));
  out += metrics::formatTable(rows, metrics::TableFormat::Html);

  // Table 2 when runs are FeudalNav's ablation rows (their configs name the modules).
  std::vector<metrics::AblationRow> ablation;
  for (const Agent& a : agents) {
    const auto it = std::find_if(runs.begin(), runs.end(), [&](const Run& r) { return r.dir == a.dir; });
    if (it == runs.end() || !it->has_config || !it->config.agent_options.count("mpm")) continue;
    ablation.push_back({metrics::ablationOfColumns(it->config.table_columns), a.row});
  }
  if (!ablation.empty()) {
    for (auto& r : metrics::paperAblationRows()) ablation.push_back(std::move(r));
    out += "<h2>Table 2 (FeudalNav's modules)</h2>\n" + metrics::formatAblationTable(ablation, metrics::TableFormat::Html);
  }

  out += "<h2>Path length over shortest length</h2>\n<p>Every episode run; below 1: the agent stopped inside the "
         "success radius before walking the whole shortest path.</p>\n";
  for (size_t k = 0; k < agents.size(); ++k) out += histogramSvg(agents[k], static_cast<int>(k));

  out += "<h2>Where episodes failed</h2>\n<p>Per split: success; stopped away (STOP beyond 1 m, never within it); "
         "recognition miss (within 1 m facing the goal view, no stop there); near but not facing; exploration miss "
         "(never within 1 m); agent or episode error. <code>navbench failures RUN_DIR</code> prints the same.</p>\n";
  out += failureLegend();
  for (const Agent& a : agents) out += failureBars(a);

  out += "<h2>Episodes: best, worst and one at random per split</h2>\n";
  for (const Agent& a : agents) out += gallery(a);

  out += "<h2>Provenance</h2>\n";
  for (const Run& run : runs) out += provenanceBlock(run);
  out += "</main></body></html>\n";
  return out;
}

}  // namespace navbench::eval
