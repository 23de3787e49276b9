#pragma once
// Image files of a demonstration set in LAVN's layout, for users who want
// files rather than poses (`demos generate --export-images`). For trajectory
// k of scene "train_003.glb" the folder traj_train_003_<k>/ holds, one entry
// per decision (the frame its click was made on, 640x480):
//   rgb_XXXXX.jpg     the RGB frame
//   depth_XXXXX.png   16-bit depth in millimetres (round(1000 m), 0 = no geometry,
//                     saturated at 65535)
//   worker_graph.json LAVN's keys: nodeK {img_path, depth_path, location [x, y, z]
//                     (Y up, meters), orientation (degrees in [0, 360), counter-
//                     clockwise from -Z), click_point [u, v], reason}, edges (the
//                     chain's symmetric 0/1 adjacency matrix), goal_location null,
//                     start_location, landmarks [], actions (per node, its 0-2
//                     action names), env_name
//   trajectory.json   {scene_id, steps: [{rgb, depth, position, yaw_deg, click,
//                     actions, collided}]}
// Paths inside the JSON files are relative to the folder. A folder is written
// under a hidden temporary name and renamed when complete, so a traj_* folder
// that exists is whole.
#include "demos/DemoGenerator.h"

#include <string>
#include <vector>

namespace navbench::demos {

struct LavnExportSummary {
  int trajectories = 0;
  long long frames = 0;
  double seconds = 0.0;
};

/// "traj_<scene id without its extension>_<k>".
std::string lavnFolderName(const std::string& scene_id, size_t k);

/// Re-renders every decision of the complete set in `dir` (RGB-D, 640x480 at
/// the generator's camera) and writes the folders above into `dir`, replacing
/// folders of the same name; trajectories run on `threads` workers (0 = one
/// per core), each with its own simulator. Throws navbench::Error when a
/// trajectory's scene is not among `scenes` or has another hash, or a file
/// cannot be written.
LavnExportSummary exportLavn(const std::string& dir, const std::vector<DemoScene>& scenes, int threads);

}  // namespace navbench::demos
