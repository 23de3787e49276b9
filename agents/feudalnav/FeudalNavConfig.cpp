#include "agents/feudalnav/FeudalNavConfig.h"

#include "core/Error.h"
#include "core/Json.h"
#include "perception/KeypointMatcher.h"

#include <limits>

#include <array>

namespace navbench::feudalnav {

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(WayNetPreset, name, width, height, resnet_width, epochs, batch, lr,
                                                crop_width, crop_height, frame_fraction, head, grid_cols, grid_rows,
                                                sigma_cells)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(WorkerPreset, name, depth_width, depth_height, epochs, batch, lr)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(GoalConfig, alpha_k, alpha_m, psi, stop_depth_m, min_inliers, gate,
                                                match_width, match_height, max_features, detector, filter,
                                                inlier_saturation, pose_stop_m)

namespace {

struct InputInfo {
  WayNetInput input;
  const char* name;
  const char* label;
  int frames;
  bool depth, map;
};
constexpr std::array<InputInfo, 5> kInputs{{{WayNetInput::Rgb, "rgb", "RGB", 1, false, false},
                                            {WayNetInput::Rgbd, "rgbd", "RGBD", 1, true, false},
                                            {WayNetInput::Rgbd3, "3rgbd", "3 RGBD", 3, true, false},
                                            {WayNetInput::RgbdM, "rgbd-m", "RGBD-M", 1, true, true},
                                            {WayNetInput::Rgbd3M, "3rgbd-m", "3 RGBD-M", 3, true, true}}};

const InputInfo& info(WayNetInput input) { return kInputs[static_cast<size_t>(input)]; }

/// `from` parsed into T with `what` naming the source in errors.
template <class T>
T parsed(const nlohmann::json& from, T defaults, const char* what) {
  try {
    nlohmann::json merged = defaults;
    if (!from.is_object()) fail("{}: expected an object, got {}", what, from.dump());
    for (const auto& [key, value] : from.items()) {
      if (!merged.contains(key)) fail("{}: unknown field '{}'", what, key);
      // Numbers range-checked against the field's type (an int field of 1e300 is a named error).
      const JsonField field(value, what, key);
      if (merged[key].is_number_integer())
        merged[key] = field.asInt64(std::numeric_limits<int>::min(), std::numeric_limits<int>::max());
      else if (merged[key].is_number_float())
        merged[key] = field.asDouble();
      else
        merged[key] = value;
    }
    return merged.get<T>();
  } catch (const nlohmann::json::exception& e) {
    fail("{}: {}", what, e.what());
  }
}

}  // namespace

const char* wayNetInputName(WayNetInput input) { return info(input).name; }
const char* wayNetInputLabel(WayNetInput input) { return info(input).label; }
int wayNetFrames(WayNetInput input) { return info(input).frames; }
bool wayNetUsesDepth(WayNetInput input) { return info(input).depth; }
bool wayNetUsesMap(WayNetInput input) { return info(input).map; }
int wayNetChannels(WayNetInput input) {
  return info(input).frames * (info(input).depth ? 4 : 3) + (info(input).map ? 3 : 0);
}

WayNetInput parseWayNetInput(const std::string& name) {
  for (const InputInfo& i : kInputs)
    if (name == i.name) return i.input;
  fail("unknown waynet input '{}' (expected rgb, rgbd, 3rgbd, rgbd-m or 3rgbd-m)", name);
}

const char* workerName(WorkerKind worker) { return worker == WorkerKind::Det ? "det" : "cl"; }
const char* workerLabel(WorkerKind worker) { return worker == WorkerKind::Det ? "Det" : "Cl"; }
WorkerKind parseWorker(const std::string& name) {
  if (name == "det") return WorkerKind::Det;
  if (name == "cl") return WorkerKind::Cl;
  fail("unknown worker '{}' (expected det or cl)", name);
}

std::optional<MpmVariant> parseMapChoice(const std::string& name) {
  if (name == "none") return std::nullopt;
  if (name != "H" && name != "C" && name != "A") fail("unknown mpm '{}' (expected none, H, C or A)", name);
  return parseMpmVariant(name);
}
std::string mapChoiceName(const std::optional<MpmVariant>& map) { return map ? mpmVariantName(*map) : "none"; }

std::string wayNetDirName(const std::optional<MpmVariant>& map, WayNetInput input) {
  return "waynet-" + mapChoiceName(map) + "-" + wayNetInputName(input);
}

WayNetPreset wayNetPreset(const std::string& name) {
  // quick: tests (seconds). cpu: 2 cores, ~1 min an epoch on the paper
  // demos. paper: the paper's 640x480, full-width ResNet-18, 250 epochs at
  // batch 16, lr 1e-4.
  const auto preset = [](const char* n, int w, int h, int resnet_width, int epochs, int batch, double lr) {
    WayNetPreset p;
    p.name = n;
    p.width = w;
    p.height = h;
    p.resnet_width = resnet_width;
    p.epochs = epochs;
    p.batch = batch;
    p.lr = lr;
    return p;
  };
  if (name == "quick") return preset("quick", 48, 36, 8, 3, 16, 2e-3);
  if (name == "cpu") return preset("cpu", 96, 72, 16, 12, 32, 5e-4);
  if (name == "paper") return preset("paper", 640, 480, 64, 250, 16, 1e-4);
  fail("unknown waynet preset '{}' (expected quick, cpu or paper)", name);
}

WorkerPreset workerPreset(const std::string& name) {
  if (name == "quick") return {"quick", 32, 24, 20, 64, 3e-3};
  if (name == "cpu") return {"cpu", 32, 24, 8, 128, 1e-3};
  if (name == "paper") return {"paper", 80, 60, 2, 128, 1e-4};
  fail("unknown worker preset '{}' (expected quick, cpu or paper)", name);
}

nlohmann::json wayNetPresetJson(const WayNetPreset& p) {
  nlohmann::json j = p;
  if (p.head == "regression")
    for (const char* key : {"head", "grid_cols", "grid_rows", "sigma_cells"}) j.erase(key);
  return j;
}
WayNetPreset wayNetPresetFromJson(const nlohmann::json& j) {
  WayNetPreset p = parsed<WayNetPreset>(j, wayNetPreset("cpu"), "waynet config");
  checkWayNetPreset(p);
  return p;
}
void checkWayNetPreset(const WayNetPreset& p) {
  if (p.head != "regression" && p.head != "heatmap")
    fail("waynet config: unknown field value head '{}' (expected regression or heatmap)", p.head);
  if (p.grid_cols < 2 || p.grid_rows < 2 || p.grid_cols > 640 || p.grid_rows > 480)
    fail("waynet config: grid_cols x grid_rows must lie in [2, 640] x [2, 480], got {} x {}", p.grid_cols,
         p.grid_rows);
  if (!(p.sigma_cells > 0.0 && p.sigma_cells <= 100.0))
    fail("waynet config: sigma_cells must lie in (0, 100], got {}", p.sigma_cells);
}
nlohmann::json workerPresetJson(const WorkerPreset& p) { return p; }
WorkerPreset workerPresetFromJson(const nlohmann::json& j) {
  return parsed<WorkerPreset>(j, workerPreset("cpu"), "worker config");
}
nlohmann::json goalConfigJson(const GoalConfig& g) {
  // The matcher's fields are written only where they differ from ORB with
  // the ratio test and saturation 50, the matcher of manifests made before
  // they existed: those files and the tables citing their hashes stay valid.
  nlohmann::json j = g;
  const GoalConfig d;
  if (g.detector == d.detector) j.erase("detector");
  if (g.filter == d.filter) j.erase("filter");
  if (g.inlier_saturation == d.inlier_saturation) j.erase("inlier_saturation");
  if (g.pose_stop_m == d.pose_stop_m) j.erase("pose_stop_m");
  return j;
}
void checkGoalConfig(const GoalConfig& g) {
  for (double v : {g.alpha_k, g.alpha_m, g.psi})
    if (!(v >= 0.0 && v <= 1.0)) fail("goal config: alpha_k, alpha_m and psi must lie in [0, 1], got {}", v);
  if (!(g.stop_depth_m > 0.0) || !(g.gate >= 0.0) || g.match_width < 16 || g.match_height < 16 || g.max_features < 8)
    fail("goal config: stop_depth_m > 0, gate >= 0, match size >= 16 and max_features >= 8 are required");
  perception::detectorFromName(g.detector, "goal config: detector");
  perception::matchFilterFromName(g.filter, "goal config: filter");
  if (g.inlier_saturation < 1) fail("goal config: inlier_saturation must be at least 1, got {}", g.inlier_saturation);
  if (!(g.pose_stop_m >= 0.0)) fail("goal config: pose_stop_m must be >= 0 (0: none), got {}", g.pose_stop_m);
}

GoalConfig goalConfigFromJson(const nlohmann::json& j) {
  GoalConfig g = parsed<GoalConfig>(j, GoalConfig{}, "goal config");
  checkGoalConfig(g);
  return g;
}

std::string AblationRow::configName() const {
  return mapChoiceName(map) + "-" + wayNetInputName(waynet) + "-" + workerName(worker);
}

const std::vector<AblationRow>& ablationRows() {
  using I = WayNetInput;
  using W = WorkerKind;
  const auto H = MpmVariant::Heat, C = MpmVariant::Clusters, A = MpmVariant::All;
  static const std::vector<AblationRow> rows = {
      {std::nullopt, I::Rgb, W::Det}, {std::nullopt, I::Rgbd, W::Det}, {std::nullopt, I::Rgbd3, W::Det},
      {C, I::RgbdM, W::Det},          {C, I::Rgbd3M, W::Det},          {A, I::RgbdM, W::Det},
      {A, I::Rgbd3M, W::Det},         {H, I::RgbdM, W::Det},           {H, I::Rgbd3M, W::Det},
      {H, I::RgbdM, W::Cl},           {H, I::Rgbd3M, W::Cl}};
  return rows;
}

}  // namespace navbench::feudalnav
