#pragma once
// A FeudalNav model directory's manifest, model.json: the one type that
// reads and writes its keys. `train feudalnav` writes it last (its presence
// means the model is complete); the agent reads it to find its parts.
// Layout of the directory: FeudalNavConfig.h.
#include "agents/feudalnav/FeudalNavConfig.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace navbench::feudalnav {

struct FeudalNavManifest {
  std::string preset;                          ///< quick, cpu or paper
  std::string hlm = "hlm";                     ///< the HLM's subdirectory
  std::string worker = "worker-cl";            ///< the Cl worker's subdirectory
  std::string goal_calibration = "goal_calibration.json";
  GoalConfig goal;                             ///< the calibrated stop thresholds
  /// Per WayNet subdirectory (waynet-MAP-INPUT): its held-out figures.
  nlohmann::ordered_json waynets = nlohmann::ordered_json::object();
  nlohmann::ordered_json agent_default = {{"mpm", "H"}, {"waynet", "rgbd-m"}, {"worker", "cl"}};
  nlohmann::ordered_json deviations_from_paper = nlohmann::ordered_json::object();
  std::string demos;                           ///< the demonstration set, by name
  std::string demos_manifest_fnv1a64 = "none";
  std::vector<std::string> held_out_homes;
  std::string git_revision = "unknown";
  nlohmann::ordered_json provenance = nlohmann::ordered_json::object();
  /// Keys this type does not model (notes added by hand), kept as they are.
  nlohmann::ordered_json extras = nlohmann::ordered_json::object();
};

/// The manifest as model.json's text (2-space indented, newline-terminated).
std::string feudalNavManifestText(const FeudalNavManifest& m);
/// Parses model.json's text; `source` names it in errors. Throws
/// navbench::Error naming the source and field for malformed JSON, another
/// kind of model, or a missing or mistyped field.
FeudalNavManifest parseFeudalNavManifest(const std::string& text, const std::string& source);
/// Reads PATH (a model.json).
FeudalNavManifest readFeudalNavManifest(const std::string& path);
/// Writes PATH atomically.
void writeFeudalNavManifest(const std::string& path, const FeudalNavManifest& m);

}  // namespace navbench::feudalnav
