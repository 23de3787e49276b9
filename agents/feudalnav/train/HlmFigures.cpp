// The high-level manager's figures and speed, from a trained model directory
// (navbench train hlm) and the demonstration set it was trained on:
//  `navbench viz latent --demos DIR --scenes DIR --models MODEL_DIR --out DIR [--json]`
//    the paper's Fig. 3: Spearman's rho between latent and geodesic distance
//    over pairs of frames of the held-out homes, per encoder (SMoG, MoCo, a
//    random ResNet-18), and the distance matrices along one trajectory.
//  `navbench viz mpm --demos DIR --scenes DIR --models MODEL_DIR --trajectory N --out DIR [--json]`
//    the paper's Fig. 2: the memory proxy map growing along trajectory N,
//    beside its true top-down path; and revisit_spearman over the held-out
//    trajectories.
//  `navbench bench hlm --models MODEL_DIR [--json]`: ms_per_step (encode +
//    imitator + MPM update + crop) and match_ms.
#include "agents/feudalnav/HlmManifest.h"
#include "agents/feudalnav/HlmModel.h"

#include "core/AtomicFile.h"
#include "perception/KeypointMatcher.h"
#include "agents/feudalnav/MemoryProxyMap.h"
#include "agents/PluginCli.h"
#include "agents/feudalnav/train/HlmFigures.h"
#include "learn/LatentEncoder.h"
#include "demos/TrainHomes.h"
#include "core/Error.h"
#include "core/ParallelFor.h"
#include "core/SeededRng.h"
#include "core/Spearman.h"
#include "demos/Trajectory.h"
#include "nav/Geodesic.h"
#include "nav/NavigableSpace.h"
#include "scenes/TopDown.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <set>

namespace navbench::feudalnav {

namespace {

namespace fs = std::filesystem;
using learn::LatentEncoder;

/// The manifest of an HLM model directory.
HlmManifest readModel(const std::string& dir) {
  const fs::path path = fs::path(dir) / "model.json";
  if (!fs::exists(path)) fail("'{}' is missing: train the model with `navbench train hlm`", path.string());
  return readHlmManifest(path.string());
}

/// The held-out homes' trajectories of a set, with their scenes: frames
/// the model never trained on.
struct HeldOut {
  std::vector<size_t> set_index;  ///< each trajectory's index in the whole set
  std::unique_ptr<demos::DemoFrames> frames;
};

HeldOut loadHeldOut(const std::string& demos_dir, const std::string& scenes_dir, const HlmManifest& model) {
  const std::vector<std::string>& homes = model.held_out_homes;
  if (homes.empty())
    fail("the model holds no home out of training (train it with --hold-out-every on a set of enough homes)");
  const std::set<std::string> held(homes.begin(), homes.end());
  std::vector<demos::Trajectory> all = demos::DemoFrames::readSet(demos_dir), kept;
  HeldOut h;
  for (size_t t = 0; t < all.size(); ++t)
    if (held.count(all[t].scene_id)) {
      h.set_index.push_back(t);
      kept.push_back(std::move(all[t]));
    }
  if (kept.empty()) fail("'{}' has no trajectory in the model's held-out homes", demos_dir);
  std::map<std::string, demos::FrameScene> scenes = demos::loadFrameScenes(scenes_dir, kept);
  h.frames = std::make_unique<demos::DemoFrames>(std::move(kept), std::move(scenes));
  return h;
}

/// Features of the given decisions (rows in that order).
std::vector<float> encode(const demos::DemoFrames& data, const std::vector<size_t>& decisions, LatentEncoder& enc) {
  demos::FramePrefetcher loader(data, splitBatches(decisions, 64), enc.width(), enc.height(), 1);
  ImageBatch b;
  std::vector<float> all, part;
  while (loader.next(b)) {
    enc.encode(b, part);
    all.insert(all.end(), part.begin(), part.end());
  }
  return all;
}

float featureDistance(const std::vector<float>& f, int dim, size_t a, size_t b) {
  double s = 0.0;
  for (int d = 0; d < dim; ++d) {
    const double v = f[a * static_cast<size_t>(dim) + static_cast<size_t>(d)] - f[b * static_cast<size_t>(dim) + static_cast<size_t>(d)];
    s += v * v;
  }
  return static_cast<float>(std::sqrt(s));
}

/// A matrix as a colour-mapped square image with a title above it.
cv::Mat matrixPanel(const Eigen::MatrixXf& m, const std::string& title, int side) {
  const float hi = std::max(m.maxCoeff(), 1e-6f);
  cv::Mat grey(static_cast<int>(m.rows()), static_cast<int>(m.cols()), CV_8UC1);
  for (int r = 0; r < grey.rows; ++r)
    for (int c = 0; c < grey.cols; ++c) grey.at<uchar>(r, c) = static_cast<uchar>(std::lround(255.0f * m(r, c) / hi));
  cv::Mat colour, big;
  cv::applyColorMap(grey, colour, cv::COLORMAP_VIRIDIS);
  cv::resize(colour, big, cv::Size(side, side), 0, 0, cv::INTER_NEAREST);
  cv::Mat panel(side + 28, side, CV_8UC3, cv::Scalar(255, 255, 255));
  big.copyTo(panel(cv::Rect(0, 28, side, side)));
  cv::putText(panel, title, {4, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  return panel;  // BGR
}

struct LatentOptions {
  std::string demos, scenes, models, out;
  int pairs_per_home = 4000, matrix_frames = 120, trajectory = -1, threads = 0;
  bool json = false;
};

void vizLatent(const LatentOptions& o) {
  const HlmManifest model = readModel(o.models);
  const HeldOut held = loadHeldOut(o.demos, o.scenes, model);
  const demos::DemoFrames& data = *held.frames;
  // Per home: its navigable space and geodesic, and pairs of its decisions.
  std::map<std::string, std::vector<size_t>> of_home;
  for (size_t i = 0; i < data.size(); ++i) of_home[data.trajectoryOf(i).scene_id].push_back(i);
  std::map<std::string, std::unique_ptr<nav::Geodesic>> geodesic;
  for (const auto& [id, decisions] : of_home) {
    std::fprintf(stderr, "viz latent: geodesic of %s ...\n", id.c_str());
    geodesic[id] = std::make_unique<nav::Geodesic>(nav::NavigableSpace::build(*data.scenes().at(id).scene));
  }
  std::vector<std::pair<size_t, size_t>> pairs;
  std::vector<double> truth;
  std::mt19937_64 rng(mixSeed(5));
  for (const auto& [id, decisions] : of_home) {
    const nav::Geodesic& g = *geodesic[id];
    for (int k = 0; k < o.pairs_per_home; ++k) {
      const size_t a = decisions[uniformIndex(rng, decisions.size())], b = decisions[uniformIndex(rng, decisions.size())];
      if (a == b) continue;
      const float d = g.distance(data.decision(a).pose.position, data.decision(b).pose.position);
      if (!std::isfinite(d)) continue;
      pairs.emplace_back(a, b);
      truth.push_back(d);
    }
  }
  if (pairs.size() < 2) fail("viz latent: fewer than two reachable pairs in the held-out homes");
  // The trajectory of the picture: --trajectory (an index into the set) or the first held out.
  size_t pic = 0;
  if (o.trajectory >= 0) {
    const auto it = std::find(held.set_index.begin(), held.set_index.end(), static_cast<size_t>(o.trajectory));
    if (it == held.set_index.end()) fail("--trajectory {} is not in a held-out home", o.trajectory);
    pic = static_cast<size_t>(it - held.set_index.begin());
  }
  std::vector<size_t> pic_rows;  // decisions along it, subsampled to matrix_frames
  {
    size_t first = 0;
    for (size_t t = 0; t < pic; ++t) first += data.trajectories()[t].decisions.size();
    const size_t n = data.trajectories()[pic].decisions.size();
    const size_t m = std::min(n, static_cast<size_t>(std::max(2, o.matrix_frames)));
    for (size_t k = 0; k < m; ++k) pic_rows.push_back(first + k * n / m);
  }
  const size_t m = pic_rows.size();
  Eigen::MatrixXf gt(m, m);
  const nav::Geodesic& gpic = *geodesic[data.trajectories()[pic].scene_id];
  for (size_t i = 0; i < m; ++i)
    for (size_t j = 0; j <= i; ++j) {
      float d = i == j ? 0.0f : gpic.distance(data.decision(pic_rows[i]).pose.position, data.decision(pic_rows[j]).pose.position);
      if (!std::isfinite(d)) d = 0.0f;
      gt(i, j) = gt(j, i) = d;
    }
  const int side = 320;
  std::vector<cv::Mat> panels = {matrixPanel(gt, "geodesic (ground truth)", side)};

  std::vector<size_t> all(data.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = i;
  nlohmann::ordered_json rho = nlohmann::ordered_json::object();
  for (const std::string& name : learn::latentEncoderNames()) {
    if (name == "moco" && !fs::exists(fs::path(o.models) / "moco" / "encoder.pt")) {
      rho[name] = nullptr;
      std::fprintf(stderr, "viz latent: no MoCo encoder in %s (train with --baselines): skipped\n", o.models.c_str());
      continue;
    }
    std::fprintf(stderr, "viz latent: encoding %zu frames with %s ...\n", data.size(), name.c_str());
    std::unique_ptr<LatentEncoder> enc = learn::loadLatentEncoder(o.models, name, o.threads);
    const std::vector<float> f = encode(data, all, *enc);
    const int dim = enc->dimension();
    std::vector<double> latent(pairs.size());
    for (size_t k = 0; k < pairs.size(); ++k) latent[k] = featureDistance(f, dim, pairs[k].first, pairs[k].second);
    rho[name] = spearman(latent, truth);
    Eigen::MatrixXf lm(m, m);
    for (size_t i = 0; i < m; ++i)
      for (size_t j = 0; j < m; ++j) lm(i, j) = featureDistance(f, dim, pic_rows[i], pic_rows[j]);
    panels.push_back(matrixPanel(lm, fmt::format("{} (rho {:.2f})", name, rho[name].get<double>()), side));
  }
  cv::Mat row;
  cv::hconcat(panels, row);
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec) fail("--out: cannot create '{}': {}", o.out, ec.message());
  const std::string png = (fs::path(o.out) / "latent_distances.png").string();
  if (!cv::imwrite(png, row)) fail("cannot write '{}'", png);

  nlohmann::ordered_json j;
  j["spearman"] = rho;
  j["pairs"] = pairs.size();
  j["held_out_homes"] = model.held_out_homes;
  j["frames"] = data.size();
  j["distance"] = {{"latent", "Euclidean between L2-normalised features"},
                   {"truth", "geodesic between the frames' positions (nav::Geodesic)"}};
  j["matrix"] = {{"trajectory", held.set_index[pic]}, {"frames", m}, {"png", png}};
  j["smog_most_distance_preserving"] =
      rho["smog"].is_number() && std::all_of(rho.begin(), rho.end(), [&](const auto& v) {
        return !v.is_number() || v.template get<double>() <= rho["smog"].template get<double>();
      });
  writeFileAtomic((fs::path(o.out) / "latent.json").string(), j.dump(2) + "\n");
  if (o.json) {
    std::printf("%s\n", j.dump().c_str());
    return;
  }
  std::printf("Spearman's rho, latent vs geodesic distance, %zu pairs of %zu held-out frames:\n", pairs.size(), data.size());
  for (const auto& [name, v] : rho.items())
    std::printf("  %-12s %s\n", name.c_str(), v.is_number() ? fmt::format("{:.3f}", v.get<double>()).c_str() : "-");
  std::printf("wrote %s and latent.json\n", png.c_str());
}

/// Imitator coordinates of a trajectory's decisions (rows of `data` from `first`).
std::vector<Eigen::Vector2f> mapLocations(const demos::DemoFrames& data, size_t first, size_t n, LatentEncoder& enc,
                                          IsomapImitator& imitator) {
  std::vector<size_t> rows(n);
  for (size_t k = 0; k < n; ++k) rows[k] = first + k;
  const std::vector<float> f = encode(data, rows, enc);
  std::vector<float> xy;
  imitator.project(f.data(), n, xy);
  std::vector<Eigen::Vector2f> out(n);
  for (size_t k = 0; k < n; ++k) out[k] = {xy[2 * k], xy[2 * k + 1]};
  return out;
}

struct MpmOptions {
  std::string demos, scenes, models, out;
  std::vector<double> sigma_sweep;  ///< H's sigma_px values to report revisit_spearman at besides the model's
  int trajectory = -1, snapshots = 4, threads = 0;
  double revisit_meters = 1.0;
  bool json = false;
};

void vizMpm(const MpmOptions& o) {
  const HlmManifest model = readModel(o.models);
  const HeldOut held = loadHeldOut(o.demos, o.scenes, model);
  const demos::DemoFrames& data = *held.frames;
  MemoryProxyMapConfig cfg = model.mpm.value_or(MemoryProxyMapConfig{});
  std::unique_ptr<LatentEncoder> enc = learn::loadLatentEncoder(o.models, "smog", o.threads);
  std::unique_ptr<IsomapImitator> imitator = loadIsomapImitator(o.models, o.threads);

  size_t pic = 0;
  if (o.trajectory >= 0) {
    const auto it = std::find(held.set_index.begin(), held.set_index.end(), static_cast<size_t>(o.trajectory));
    if (it == held.set_index.end()) fail("--trajectory {} is not in a held-out home (held out: {})", o.trajectory, nlohmann::json(held.set_index).dump());
    pic = static_cast<size_t>(it - held.set_index.begin());
  }
  // revisit_spearman: per held-out step, the map value at the predicted
  // location before adding it vs the earlier frames within revisit_meters.
  nlohmann::ordered_json variants = nlohmann::ordered_json::object();
  std::vector<Eigen::Vector2f> pic_xy;
  size_t first = 0;
  std::map<MpmVariant, std::pair<std::vector<double>, std::vector<double>>> samples;
  std::vector<std::vector<double>> sweep_values(o.sigma_sweep.size());
  std::vector<double> revisits;  // per step, the earlier frames within revisit_meters
  // Controls: the step's index in its trajectory (a memory that only counts
  // time), and the H map of the same locations in shuffled order.
  std::vector<double> elapsed, shuffled;
  std::mt19937_64 shuffle_rng(mixSeed(9));
  for (size_t t = 0; t < data.trajectories().size(); ++t) {
    const demos::Trajectory& tr = data.trajectories()[t];
    const size_t n = tr.decisions.size();
    const std::vector<Eigen::Vector2f> xy = mapLocations(data, first, n, *enc, *imitator);
    if (t == pic) pic_xy = xy;
    std::vector<double> near(n, 0.0);
    for (size_t k = 0; k < n; ++k)
      for (size_t e = 0; e < k; ++e)
        near[k] += (tr.decisions[e].pose.position - tr.decisions[k].pose.position).norm() <= o.revisit_meters;
    revisits.insert(revisits.end(), near.begin(), near.end());
    // The value at each step's location before the step is added.
    auto walk = [&](const MemoryProxyMapConfig& c, std::vector<double>& values) {
      MemoryProxyMap map(c);
      for (size_t k = 0; k < n; ++k) {
        values.push_back(map.value(xy[k]));
        map.add(xy[k]);
      }
    };
    for (MpmVariant v : {MpmVariant::Heat, MpmVariant::All}) {
      MemoryProxyMapConfig c = cfg;
      c.variant = v;
      walk(c, samples[v].first);
    }
    for (size_t k = 0; k < n; ++k) elapsed.push_back(static_cast<double>(k));
    {
      std::vector<Eigen::Vector2f> order(xy.size());
      const std::vector<size_t> perm = sampleOrder(xy.size(), &shuffle_rng);
      for (size_t k = 0; k < xy.size(); ++k) order[k] = xy[perm[k]];
      MemoryProxyMap map(cfg);
      for (size_t k = 0; k < n; ++k) {
        shuffled.push_back(map.value(order[k]));
        map.add(order[k]);
      }
    }
    for (size_t k = 0; k < o.sigma_sweep.size(); ++k) {
      MemoryProxyMapConfig c = cfg;
      c.variant = MpmVariant::Heat;
      c.sigma_px = o.sigma_sweep[k];
      walk(c, sweep_values[k]);
    }
    first += n;
  }
  for (auto& [v, s] : samples) variants[mpmVariantName(v)] = spearman(s.first, revisits);
  nlohmann::ordered_json sweep = nlohmann::ordered_json::array();
  for (size_t k = 0; k < o.sigma_sweep.size(); ++k)
    sweep.push_back({{"sigma_px", o.sigma_sweep[k]}, {"revisit_spearman", spearman(sweep_values[k], revisits)}});

  // The picture: the H map at each snapshot, cropped to the trajectory's extent, and the true path.
  const demos::Trajectory& tr = data.trajectories()[pic];
  MemoryProxyMap map(cfg);
  Eigen::Vector2f lo = pic_xy.front(), hi = pic_xy.front();
  for (const auto& p : pic_xy) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Eigen::Vector2f plo = map.toPixel(lo), phi = map.toPixel(hi);
  const int margin = static_cast<int>(4 * cfg.sigma_px) + 8;
  cv::Rect box(static_cast<int>(std::min(plo.x(), phi.x())) - margin, static_cast<int>(std::min(plo.y(), phi.y())) - margin,
               static_cast<int>(std::abs(phi.x() - plo.x())) + 2 * margin, static_cast<int>(std::abs(phi.y() - plo.y())) + 2 * margin);
  box &= cv::Rect(0, 0, cfg.width, cfg.height);
  if (box.area() == 0) box = cv::Rect(0, 0, cfg.width, cfg.height);
  const int side = 300;
  std::vector<cv::Mat> panels;
  const int snaps = std::max(1, o.snapshots);
  size_t next = 0;
  for (int s = 1; s <= snaps; ++s) {
    const size_t until = tr.decisions.size() * static_cast<size_t>(s) / static_cast<size_t>(snaps);
    for (; next < until; ++next) map.add(pic_xy[next]);
    cv::Mat rgb = map.picture()(box).clone(), bgr, big;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    const double scale = static_cast<double>(side) / std::max(box.width, box.height);
    cv::resize(bgr, big, cv::Size(), scale, scale, cv::INTER_AREA);
    cv::Mat panel(side + 28, side, CV_8UC3, cv::Scalar(255, 255, 255));
    big.copyTo(panel(cv::Rect(0, 28, big.cols, big.rows)));
    cv::putText(panel, fmt::format("MPM (H) after {} steps", until), {4, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    panels.push_back(panel);
  }
  {
    scenes::TopDownMap top = scenes::renderTopDown(*data.scenes().at(tr.scene_id).scene);
    std::vector<Eigen::Vector3f> path;
    for (const demos::Decision& d : tr.decisions) path.push_back(d.pose.position);
    scenes::drawPolyline(top, path, cv::Scalar(230, 60, 30), 3);
    scenes::drawPoint(top, path.front(), cv::Scalar(40, 200, 40), 8);
    cv::Mat bgr, big;
    cv::cvtColor(top.rgb, bgr, cv::COLOR_RGB2BGR);
    const double scale = static_cast<double>(side) / std::max(bgr.cols, bgr.rows);
    cv::resize(bgr, big, cv::Size(), scale, scale, cv::INTER_AREA);
    cv::Mat panel(side + 28, side, CV_8UC3, cv::Scalar(255, 255, 255));
    big.copyTo(panel(cv::Rect(0, 28, big.cols, big.rows)));
    cv::putText(panel, "true path (top-down)", {4, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    panels.push_back(panel);
  }
  cv::Mat row;
  cv::hconcat(panels, row);
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec) fail("--out: cannot create '{}': {}", o.out, ec.message());
  const std::string png = (fs::path(o.out) / fmt::format("mpm_trajectory_{:04d}.png", held.set_index[pic])).string();
  if (!cv::imwrite(png, row)) fail("cannot write '{}'", png);

  nlohmann::ordered_json j;
  j["revisit_spearman"] = variants["H"];
  j["revisit_spearman_by_variant"] = variants;
  j["revisit_meters"] = o.revisit_meters;
  if (!sweep.empty()) j["sigma_sweep"] = sweep;
  j["controls"] = {{"elapsed_steps", spearman(elapsed, revisits)},
                   {"shuffled_locations", spearman(shuffled, revisits)}};
  j["steps"] = revisits.size();
  j["held_out_trajectories"] = held.set_index;
  j["trajectory"] = held.set_index[pic];
  j["mpm"] = mpmConfigJson(cfg);
  j["png"] = png;
  writeFileAtomic((fs::path(o.out) / "mpm.json").string(), j.dump(2) + "\n");
  if (o.json) {
    std::printf("%s\n", j.dump().c_str());
    return;
  }
  std::printf("revisit_spearman (H) %.3f, (A) %.3f over %zu steps of %zu held-out trajectories "
              "(controls: elapsed steps %.3f, shuffled locations %.3f); wrote %s\n",
              variants["H"].get<double>(), variants["A"].get<double>(), j["steps"].get<size_t>(),
              held.set_index.size(), j["controls"]["elapsed_steps"].get<double>(),
              j["controls"]["shuffled_locations"].get<double>(), png.c_str());
}

struct BenchOptions {
  std::string models;
  int steps = 200, threads = 0;
  bool json = false;
};

/// A textured 320x240 frame and a view of it under a small homography:
/// keypoint-rich like a furnished room, so the match does real work.
std::pair<cv::Mat, cv::Mat> matchFrames() {
  cv::Mat noise(240, 320, CV_8UC3), a, b;
  cv::RNG rng(3);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(noise, a, cv::Size(5, 5), 1.5);
  const cv::Matx33d h(0.98, 0.03, 4.0, -0.02, 0.99, 3.0, 0.0, 0.0, 1.0);
  cv::warpPerspective(a, b, h, a.size());
  return {a, b};
}

void benchHlm(const BenchOptions& o) {
  if (o.steps < 1) fail("--steps must be at least 1, got {}", o.steps);
  const HlmManifest model = readModel(o.models);
  const MemoryProxyMapConfig cfg = model.mpm.value_or(MemoryProxyMapConfig{});
  std::unique_ptr<LatentEncoder> enc = learn::loadLatentEncoder(o.models, "smog", o.threads);
  std::unique_ptr<IsomapImitator> imitator = loadIsomapImitator(o.models, o.threads);
  ImageBatch frame;
  frame.width = enc->width();
  frame.height = enc->height();
  frame.samples = {0};
  frame.rgbd.resize(4 * static_cast<size_t>(frame.width) * static_cast<size_t>(frame.height));
  std::mt19937_64 rng(mixSeed(1));
  for (float& v : frame.rgbd) v = static_cast<float>(uniformIndex(rng, 1000)) / 1000.0f;
  MemoryProxyMap map(cfg);
  cv::Mat view;
  std::vector<float> z, xy;
  double encode_ms = 0, imitate_ms = 0, map_ms = 0;
  using Clock = std::chrono::steady_clock;
  auto ms = [](Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
  for (int s = -5; s < o.steps; ++s) {  // 5 warm-up steps
    const auto t0 = Clock::now();
    enc->encode(frame, z);
    const auto t1 = Clock::now();
    imitator->project(z.data(), 1, xy);
    const auto t2 = Clock::now();
    const Eigen::Vector2f q(xy[0], xy[1]);
    map.add(q);
    map.crop(q, frame.width, frame.height, view);
    const auto t3 = Clock::now();
    if (s < 0) continue;
    encode_ms += ms(t0, t1);
    imitate_ms += ms(t1, t2);
    map_ms += ms(t2, t3);
  }
  const double n = o.steps;
  const auto [a, b] = matchFrames();
  const perception::KeypointMatcher matcher;
  const perception::Features fa = matcher.describe(a), fb = matcher.describe(b);
  double match_ms = 1e300, inliers = 0;
  for (int r = 0; r < 20; ++r) {
    const auto t0 = Clock::now();
    const perception::MatchResult m = matcher.match(fa, fb);
    match_ms = std::min(match_ms, ms(t0, Clock::now()));
    inliers = m.inliers;
  }
  nlohmann::ordered_json j;
  j["ms_per_step"] = (encode_ms + imitate_ms + map_ms) / n;
  j["encode_ms"] = encode_ms / n;
  j["imitator_ms"] = imitate_ms / n;
  j["mpm_update_and_crop_ms"] = map_ms / n;
  j["input"] = {frame.width, frame.height};
  j["crop"] = {frame.width, frame.height};
  j["steps"] = o.steps;
  j["match_ms"] = match_ms;
  j["match"] = {{"frame", {320, 240}}, {"detector", "orb"}, {"inliers", inliers}, {"images", "synthetic texture under a homography"}};
  j["threads"] = o.threads > 0 ? o.threads : hardwareThreads();
  j["targets"] = {{"ms_per_step", 4.0}, {"match_ms", 5.0}};
  std::printf("%s\n", o.json ? j.dump().c_str() : j.dump(2).c_str());
}

}  // namespace

void registerHlmFigureCommands(agents::PluginRegistry& r) {
  r.commands.push_back(agents::cliCommand("viz", "latent", "Fig. 3: latent vs geodesic distance on held-out homes",
                                          [](CLI::App& cmd) {
  auto l = std::make_shared<LatentOptions>();
  CLI::App* latent = &cmd;
  latent->add_option("--demos", l->demos, "the demonstration set the model was trained on")->required();
  latent->add_option("--scenes", l->scenes, "directory of its homes (.glb)")->required();
  latent->add_option("--models", l->models, "HLM model directory (navbench train hlm)")->required();
  latent->add_option("--out", l->out, "where latent_distances.png and latent.json go")->required();
  latent->add_option("--pairs-per-home", l->pairs_per_home, "random frame pairs per held-out home")->capture_default_str();
  latent->add_option("--matrix-frames", l->matrix_frames, "frames of the distance-matrix picture")->capture_default_str();
  latent->add_option("--trajectory", l->trajectory, "the picture's trajectory (set index; default the first held out)");
  latent->add_option("--threads", l->threads, "torch threads (0 = one per core)")->capture_default_str();
  latent->add_flag("--json", l->json, "one JSON line");
  latent->callback([l] { vizLatent(*l); });
  }));
  r.commands.push_back(agents::cliCommand("viz", "mpm", "Fig. 2: the memory proxy map along a trajectory; revisit_spearman",
                                          [](CLI::App& cmd) {
  auto m = std::make_shared<MpmOptions>();
  CLI::App* mpm = &cmd;
  mpm->add_option("--demos", m->demos, "the demonstration set the model was trained on")->required();
  mpm->add_option("--scenes", m->scenes, "directory of its homes (.glb)")->required();
  mpm->add_option("--models", m->models, "HLM model directory (navbench train hlm)")->required();
  mpm->add_option("--trajectory", m->trajectory, "the picture's trajectory (set index; default the first held out)");
  mpm->add_option("--out", m->out, "where mpm_trajectory_N.png and mpm.json go")->required();
  mpm->add_option("--snapshots", m->snapshots, "maps drawn along the trajectory")->capture_default_str();
  mpm->add_option("--revisit-meters", m->revisit_meters, "radius of an earlier frame that counts as a revisit")->capture_default_str();
  mpm->add_option("--sigma-sweep", m->sigma_sweep, "H sigmas (pixels) to report revisit_spearman at as well")->delimiter(',');
  mpm->add_option("--threads", m->threads, "torch threads (0 = one per core)")->capture_default_str();
  mpm->add_flag("--json", m->json, "one JSON line");
  mpm->callback([m] { vizMpm(*m); });
  }));
  r.commands.push_back(agents::cliCommand("bench", "hlm", "HLM ms_per_step (encode, imitator, MPM update, crop) and match_ms",
                                          [](CLI::App& app) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* cmd = &app;
  cmd->add_option("--models", o->models, "HLM model directory (navbench train hlm)")->required();
  cmd->add_option("--steps", o->steps, "steps timed")->capture_default_str();
  cmd->add_option("--threads", o->threads, "torch threads (0 = one per core)")->capture_default_str();
  cmd->add_flag("--json", o->json, "one JSON line");
  cmd->callback([o] { benchHlm(*o); });
  }));
}

}  // namespace navbench::feudalnav
