#pragma once
// FeudalNav's mid- and low-level tiers as configuration (torch-free): the
// WayNet input variants and the workers of the paper's Table 2, the training
// presets, the goal-matching thresholds, and the agent's options.
//
// A FeudalNav model directory (what `navbench train feudalnav` writes):
//   hlm/                      the high-level manager (HlmModel.h's layout)
//   waynet-<MPM>-<input>/     one WayNet per (map, input) pair: waynet.pt, model.json, figure4.png
//   worker-cl/                the Cl worker: worker.pt, model.json
//   model.json                the manifest: components, goal thresholds, deviations from the paper
#include "agents/feudalnav/MemoryProxyMap.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace navbench::feudalnav {

/// WayNet's input (Table 2's column): RGB, RGBD, three stacked RGBD, and
/// those with the memory proxy map's crop ("-M").
enum class WayNetInput { Rgb, Rgbd, Rgbd3, RgbdM, Rgbd3M };

/// "rgb", "rgbd", "3rgbd", "rgbd-m", "3rgbd-m".
const char* wayNetInputName(WayNetInput input);
/// The paper's spelling: "RGB", "RGBD", "3 RGBD", "RGBD-M", "3 RGBD-M".
const char* wayNetInputLabel(WayNetInput input);
/// Parses wayNetInputName's names; navbench::Error naming the value otherwise.
WayNetInput parseWayNetInput(const std::string& name);
/// Frames stacked (1 or 3), whether depth and the map crop are read.
int wayNetFrames(WayNetInput input);
bool wayNetUsesDepth(WayNetInput input);
bool wayNetUsesMap(WayNetInput input);
/// Input channels: frames x (RGB + D) + 3 map channels where used.
int wayNetChannels(WayNetInput input);

/// The low-level worker: Det (the rule of agents/DetWorker.h) or Cl (the
/// classifier network).
enum class WorkerKind { Det, Cl };
const char* workerName(WorkerKind worker);   ///< "det", "cl"
const char* workerLabel(WorkerKind worker);  ///< "Det", "Cl"
WorkerKind parseWorker(const std::string& name);

/// The map a WayNet reads: none (no -M input) or one of H, C, A.
std::optional<MpmVariant> parseMapChoice(const std::string& name);  ///< "none" -> nullopt
std::string mapChoiceName(const std::optional<MpmVariant>& map);    ///< nullopt -> "none"

/// A WayNet's directory name inside a FeudalNav model: "waynet-H-rgbd-m",
/// "waynet-none-rgbd".
std::string wayNetDirName(const std::optional<MpmVariant>& map, WayNetInput input);

struct WayNetPreset {
  std::string name;
  int width = 96, height = 72;     ///< network input (frames, depth and map crop resized to it)
  int resnet_width = 16;           ///< ResNet-18 first-stage channels (64 = the paper's)
  int epochs = 12, batch = 32;
  double lr = 5e-4;                ///< Adam
  int crop_width = 640, crop_height = 480;  ///< map canvas pixels cropped around the current location
  double frame_fraction = 1.0;     ///< of the training decisions used per epoch (a seeded subset; < 1 speeds up variants)
  /// The output: "regression" (the paper's: sigmoid (u/W, v/H), MSE) or
  /// "heatmap" (logits over grid_rows x grid_cols cells of the image,
  /// cross-entropy against a Gaussian of sigma_cells at the click; decoded by
  /// argmax refined by a soft-argmax over the 3x3 cells around it).
  std::string head = "regression";
  int grid_cols = 20, grid_rows = 15;
  double sigma_cells = 1.0;
};

struct WorkerPreset {
  std::string name;
  int depth_width = 32, depth_height = 24;  ///< depth input, area-resized from WayNet's frame
  int epochs = 2, batch = 128;
  double lr = 1e-4;
};

/// "quick" (tests), "cpu" (2 cores) or "paper"; navbench::Error otherwise.
WayNetPreset wayNetPreset(const std::string& name);
WorkerPreset workerPreset(const std::string& name);
/// The head's fields are written only for a heatmap head, so a regression
/// preset's JSON (and every manifest written before heads) stays as it was.
nlohmann::json wayNetPresetJson(const WayNetPreset& p);
WayNetPreset wayNetPresetFromJson(const nlohmann::json& j);  ///< parsed, then checkWayNetPreset
/// Throws navbench::Error naming the field for an unknown head or a grid or
/// sigma out of range.
void checkWayNetPreset(const WayNetPreset& p);
nlohmann::json workerPresetJson(const WorkerPreset& p);
WorkerPreset workerPresetFromJson(const nlohmann::json& j);

/// Goal matching and stopping (FeudalNav §3): the current frame is matched
/// against the goal image at full size with the keypoint matcher.
///  - override: confidence >= alpha_k: the waypoint is the mean of the
///    matched keypoints in the current frame;
///  - stop: confidence >= alpha_m and (the median depth at the matched
///    keypoints <= stop_depth_m or the matched hull's area ratio >= psi).
/// Matching runs only where the latent cosine distance between the frame
/// and the goal (HLM features) is <= gate (2 = always): keypoints are the
/// agent's most expensive step.
struct GoalConfig {
  double alpha_k = 0.7;        ///< the paper's (on SuperGlue scores); calibrated per model
  double alpha_m = 0.7;
  double psi = 0.85;
  double stop_depth_m = 1.0;
  int min_inliers = 12;        ///< below: no match (unrelated views reach ~18 inliers at p99)
  double gate = 2.0;           ///< latent cosine distance; 2 = match every decision
  int match_width = 640, match_height = 480;
  int max_features = 1024;     ///< keypoints per image
  std::string detector = "orb";  ///< orb, sift or akaze (perception::Detector)
  std::string filter = "ratio";  ///< tentative matches: ratio or gms (perception::MatchFilter)
  int inlier_saturation = 50;    ///< inliers at which the count stops lowering the confidence
  /// feudalnav+posecheck's: a stop of the rule stands only where the goal
  /// camera's pose estimated from the match (perception/GoalPose.h) is
  /// within this many meters; 0: none calibrated (written only when set).
  double pose_stop_m = 0.0;
};
nlohmann::json goalConfigJson(const GoalConfig& g);
GoalConfig goalConfigFromJson(const nlohmann::json& j);  ///< parsed, then checkGoalConfig
/// Throws navbench::Error naming the field for a value out of range or an unknown matcher.
void checkGoalConfig(const GoalConfig& g);

/// The agent's options (--agent-options / configs/feudalnav/*.yaml).
struct FeudalNavOptions {
  std::string model;                       ///< model directory (empty: the shipped models/feudalnav-cpu)
  std::optional<MpmVariant> map = MpmVariant::Heat;
  WayNetInput waynet = WayNetInput::RgbdM;
  WorkerKind worker = WorkerKind::Cl;
  int torch_threads = 1;                   ///< per evaluation worker
  int goal_every = 1;                      ///< match the goal every k-th decision (the paper's 1; 2 saves ~2 ms a step)
  /// After this many turns in a row (24 = a full circle) the next turn
  /// becomes MOVE_FORWARD where the Det rule's depth window is clear
  /// (0 = never): a spin breaker, not in the paper.
  int max_turns = 0;
  /// A turn straight after the opposite turn (the left-right dithering a
  /// click regressor falls into) becomes MOVE_FORWARD where the depth window
  /// is clear, else repeats the previous turn: not in the paper.
  bool no_reversal = true;
  /// Component oracles (privileged, ‡: upper bounds of a tier, never
  /// FeudalNav's row). oracle_stop: STOP at the first step within the success
  /// radius, and never the goal check's own STOP. oracle_waypoint: the
  /// demonstrations' click rule (agents/ClickRule.h, no noise) on the
  /// geodesic path replaces WayNet, feeding the same worker.
  bool oracle_stop = false;
  bool oracle_waypoint = false;
  /// feudalnav+confirm (not in the paper, not privileged): a stop needs the
  /// stop rule at two goal checks in a row. The first steers toward the
  /// matched keypoints (the override's waypoint) and makes the next decision
  /// check the goal again, whatever goal_every says.
  bool confirm = false;
  /// feudalnav+nostop (not privileged, never an entry of a table): the goal
  /// check steers as always but never stops, so an episode runs to its step
  /// limit. Its trajectories are the rollouts the goal thresholds are
  /// calibrated on per episode (bench recognition --episode-budget): until
  /// its first stop, FeudalNav walks exactly as this variant does.
  bool no_stop = false;
  /// feudalnav+posecheck (not in the paper, not privileged): where the stop
  /// rule fires, the goal camera's pose is estimated from the same match
  /// and the frame's depth (SLING's PnP, GoalPose.h), and the stop stands
  /// only if the estimate is valid and within GoalConfig::pose_stop_m;
  /// otherwise the check goes on as feudalnav+nostop's does (it steers), so
  /// the rollouts calibrate it exactly.
  bool pose_check = false;
};

/// Table 2's 11 rows in the paper's order, as (map, input, worker).
struct AblationRow {
  std::optional<MpmVariant> map;
  WayNetInput waynet;
  WorkerKind worker;
  std::string configName() const;  ///< e.g. "H-rgbd-m-cl" (configs/feudalnav/<name>.yaml)
};
const std::vector<AblationRow>& ablationRows();

}  // namespace navbench::feudalnav
