#include "episodes/DatasetStats.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <set>

namespace navbench::episodes {

Histogram::Histogram(std::vector<double> bin_edges) : edges(std::move(bin_edges)) {
  counts.assign(edges.size() > 1 ? edges.size() - 1 : 0, 0);
}

void Histogram::add(double value) {
  if (edges.size() < 2) return;
  if (value < edges.front()) {
    ++below;
    return;
  }
  if (value >= edges.back()) {
    ++above;
    return;
  }
  const auto it = std::upper_bound(edges.begin(), edges.end(), value);
  ++counts[static_cast<size_t>(it - edges.begin()) - 1];
}

namespace {

std::vector<double> range(double from, double to, double step) {
  std::vector<double> out;
  for (int i = 0; from + i * step <= to + 1e-9; ++i) out.push_back(from + i * step);
  return out;
}

Summary summarize(const std::vector<double>& v) {
  Summary s;
  if (v.empty()) return s;
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  return s;
}

}  // namespace

std::vector<SplitStats> computeStats(const std::vector<Episode>& episodes) {
  std::vector<SplitStats> out;
  for (const Split& split : kAllSplits) {
    SplitStats st;
    st.split = split;
    // The last geodesic edge is nudged past 10 so a 10.0 m episode (hard's
    // closed upper end) lands in the last bin.
    std::vector<double> geo_edges = range(1.5, 10.0, 0.5);
    geo_edges.back() = 10.0 + 1e-9;
    st.geodesic_hist = Histogram(geo_edges);
    st.ratio_hist = Histogram({0.9, 1.05, 1.1, 1.15, 1.2, 1.3, 1.5, 2.0, 3.0});
    st.heading_hist = Histogram(range(0.0, 180.0 + 15.0, 15.0));
    std::vector<double> geo, euc, ratio, heading;
    std::set<std::string> scenes;
    for (const Episode& e : episodes) {
      if (e.split() != split) continue;
      ++st.episodes;
      scenes.insert(e.scene_id);
      const double d = e.euclideanDistance();
      const double r = distanceRatio(e.length_shortest, d);
      const double h = e.headingDifferenceDeg();
      geo.push_back(e.length_shortest);
      euc.push_back(d);
      ratio.push_back(r);
      heading.push_back(h);
      st.geodesic_hist.add(e.length_shortest);
      st.ratio_hist.add(r);
      st.heading_hist.add(h);
    }
    st.scenes = static_cast<int>(scenes.size());
    st.geodesic = summarize(geo);
    st.euclidean = summarize(euc);
    st.ratio = summarize(ratio);
    st.heading_deg = summarize(heading);
    out.push_back(std::move(st));
  }
  return out;
}

namespace {

std::string formatHistogram(const std::string& title, const Histogram& h, const char* unit,
                            int precision) {
  std::string s = fmt::format("  {}:\n", title);
  int peak = std::max(h.below, h.above);
  for (int c : h.counts) peak = std::max(peak, c);
  auto bar = [&](int c) {
    const int width = peak > 0 ? (c * 40 + peak - 1) / peak : 0;
    return std::string(static_cast<size_t>(width), '#');
  };
  if (h.below > 0) {
    s += fmt::format("    {:>17} {:6d} {}\n", fmt::format("< {:.{}f}{}", h.edges.front(), precision, unit),
                     h.below, bar(h.below));
  }
  for (size_t i = 0; i < h.counts.size(); ++i) {
    s += fmt::format("    {:>17} {:6d} {}\n",
                     fmt::format("[{:.{}f}, {:.{}f})", h.edges[i], precision, h.edges[i + 1], precision),
                     h.counts[i], bar(h.counts[i]));
  }
  if (h.above > 0) {
    s += fmt::format("    {:>17} {:6d} {}\n", fmt::format(">= {:.{}f}{}", h.edges.back(), precision, unit),
                     h.above, bar(h.above));
  }
  return s;
}

nlohmann::ordered_json histogramJson(const Histogram& h) {
  nlohmann::ordered_json j;
  j["edges"] = h.edges;
  j["counts"] = h.counts;
  j["below"] = h.below;
  j["above"] = h.above;
  return j;
}

nlohmann::ordered_json summaryJson(const Summary& s) {
  return nlohmann::ordered_json{{"min", s.min}, {"mean", s.mean}, {"max", s.max}};
}

}  // namespace

std::string formatStats(const std::vector<SplitStats>& stats) {
  int total = 0;
  std::string s;
  s += fmt::format("{:<16} {:>8} {:>7} {:>22} {:>20} {:>11}\n", "split", "episodes", "scenes",
                   "geodesic m (min/mean/max)", "ratio (min/mean/max)", "heading mean");
  for (const SplitStats& st : stats) {
    total += st.episodes;
    s += fmt::format("{:<16} {:>8} {:>7} {:>6.2f} {:>6.2f} {:>6.2f}    {:>5.2f} {:>5.2f} {:>6.2f} {:>9.1f}°\n",
                     st.split.name(), st.episodes, st.scenes, st.geodesic.min, st.geodesic.mean,
                     st.geodesic.max, st.ratio.min, st.ratio.mean, st.ratio.max, st.heading_deg.mean);
  }
  s += fmt::format("{:<16} {:>8}\n", "total", total);
  for (const SplitStats& st : stats) {
    if (st.episodes == 0) continue;
    s += fmt::format("\n{} ({} episodes)\n", st.split.name(), st.episodes);
    s += formatHistogram("geodesic distance (m)", st.geodesic_hist, " m", 1);
    s += formatHistogram("geodesic / euclidean", st.ratio_hist, "", 2);
    s += formatHistogram("heading change (deg)", st.heading_hist, "°", 0);
  }
  return s;
}

std::string statsToJson(const std::vector<SplitStats>& stats) {
  nlohmann::ordered_json doc;
  int total = 0;
  nlohmann::ordered_json splits = nlohmann::ordered_json::array();
  for (const SplitStats& st : stats) {
    total += st.episodes;
    nlohmann::ordered_json j;
    j["path_type"] = pathTypeName(st.split.path_type);
    j["difficulty"] = difficultyName(st.split.difficulty);
    j["episodes"] = st.episodes;
    j["scenes"] = st.scenes;
    j["geodesic"] = summaryJson(st.geodesic);
    j["euclidean"] = summaryJson(st.euclidean);
    j["ratio"] = summaryJson(st.ratio);
    j["heading_deg"] = summaryJson(st.heading_deg);
    j["geodesic_hist"] = histogramJson(st.geodesic_hist);
    j["ratio_hist"] = histogramJson(st.ratio_hist);
    j["heading_hist"] = histogramJson(st.heading_hist);
    splits.push_back(std::move(j));
  }
  doc["total"] = total;
  doc["splits"] = std::move(splits);
  return doc.dump(2);
}

}  // namespace navbench::episodes
