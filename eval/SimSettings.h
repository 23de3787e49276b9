#pragma once
// The evaluation's motion and sensing settings (`--sim-config FILE`): sliding
// on walls, actuation noise and pose noise. Defaults are the ideal agent of
// NRNS's "w/out noise" rows; a run with other settings records them in
// config.yaml and provenance, and its table rows name them.
//
//   sliding: false                # Habitat's allow_sliding (default true)
//   actuation_noise:              # sim::ActuationNoise's fields, all default 0
//     forward_std_m: 0.02
//     turn_std_deg: 1.5
//   pose_noise:                   # sim::PoseNoise's fields
//     position_std_m: 0.01
//     accumulate: false
#include "sim/MotionNoise.h"

#include <string>

namespace YAML {
class Node;
}

namespace navbench::eval {

struct SimSettings {
  bool sliding = true;
  sim::ActuationNoise actuation;
  sim::PoseNoise pose;

  bool isDefault() const;
};

/// Reads a --sim-config YAML file. Throws navbench::Error naming the file and
/// the field for a missing or malformed file, an unknown key, a non-number or
/// a negative spread.
SimSettings readSimSettings(const std::string& file);
/// The same from YAML text; `where` names it in errors.
SimSettings parseSimSettings(const std::string& yaml_text, const std::string& where);
/// Every field, in the file's layout (parseSimSettings reads it back).
YAML::Node simSettingsNode(const SimSettings& settings);
/// The same as one line of JSON (numbers as numbers), for provenance.json.
std::string simSettingsJson(const SimSettings& settings);
/// What a table row says about non-default settings: "" for the defaults,
/// else e.g. "actuation noise, pose noise, no sliding".
std::string simSettingsLabel(const SimSettings& settings);

}  // namespace navbench::eval
