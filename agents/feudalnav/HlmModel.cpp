#include "agents/feudalnav/HlmModel.h"

#include "core/Error.h"
#include "core/Json.h"

#include <set>

namespace navbench::feudalnav {

HlmPreset hlmPreset(const std::string& name) {
  HlmPreset p;
  p.name = name;
  if (name == "paper") {
    // The paper's: full-size frames, full-width ResNet-18, SMoG 50 epochs at
    // batch 16, the imitator 2,000 epochs at batch 32, lr 1e-4 everywhere.
    p.width = 640;
    p.height = 480;
    return p;
  }
  if (name == "cpu") {
    // 2 cores: 96x72 RGB, a quarter-width ResNet-18 (128-d pooled), fewer
    // epochs and a larger learning rate for them. K = 2048 groups: the
    // paper set has ~7,300 multi-frame clusters; K = 512 preserved distances
    // less (held-out Spearman 0.33 vs 0.40).
    p.width = 96;
    p.height = 72;
    p.resnet_width = 16;
    p.smog_epochs = 5;
    p.moco_epochs = 5;
    p.groups = 2048;
    p.lr = 5e-4;
    p.imitator_epochs = 150;
    p.imitator_batch = 256;
    p.imitator_lr = 1e-3;
    return p;
  }
  if (name == "quick") {
    p.width = 64;
    p.height = 48;
    p.resnet_width = 8;
    p.pairs = 8;
    p.smog_epochs = 2;
    p.moco_epochs = 1;
    p.groups = 16;
    p.reinit_every = 20;
    p.moco_queue = 256;
    p.hidden = 256;
    p.lr = 1e-3;
    p.imitator_epochs = 40;
    p.imitator_batch = 64;
    p.imitator_lr = 3e-3;
    p.isomap_landmarks = 200;
    return p;
  }
  fail("unknown hlm preset '{}' (expected quick, cpu or paper)", name);
}

nlohmann::json hlmPresetJson(const HlmPreset& p) {
  nlohmann::json j = {{"preset", p.name},
          {"input", {p.width, p.height}},
          {"resnet_width", p.resnet_width},
          {"hidden", p.hidden},
          {"pairs_per_batch", p.pairs},
          {"smog_epochs", p.smog_epochs},
          {"moco_epochs", p.moco_epochs},
          {"groups", p.groups},
          {"reinit_every", p.reinit_every},
          {"moco_queue", p.moco_queue},
          {"lr", p.lr},
          {"imitator_epochs", p.imitator_epochs},
          {"imitator_batch", p.imitator_batch},
          {"imitator_lr", p.imitator_lr},
          {"isomap_landmarks", p.isomap_landmarks},
          {"isomap_neighbours", p.isomap_neighbours}};
  if (p.instance_weight != 0.0) j["instance_weight"] = p.instance_weight;  // off: as before the levers
  if (p.temporal_window != 0) j["temporal_window"] = p.temporal_window;
  return j;
}

HlmPreset hlmPresetFromJson(const nlohmann::json& j) {
  HlmPreset p;
  const JsonField config(j, "model config");
  auto get = [&config](const char* key, auto& field) { field = jsonValue<std::decay_t<decltype(field)>>(config.at(key)); };
  get("preset", p.name);
  std::vector<int> input;
  get("input", input);
  if (input.size() != 2 || input[0] < 1 || input[1] < 1) fail("model config: field 'input' must be [width, height]");
  p.width = input[0];
  p.height = input[1];
  get("resnet_width", p.resnet_width);
  get("hidden", p.hidden);
  get("pairs_per_batch", p.pairs);
  get("smog_epochs", p.smog_epochs);
  get("moco_epochs", p.moco_epochs);
  get("groups", p.groups);
  get("reinit_every", p.reinit_every);
  get("moco_queue", p.moco_queue);
  get("lr", p.lr);
  get("imitator_epochs", p.imitator_epochs);
  get("imitator_batch", p.imitator_batch);
  get("imitator_lr", p.imitator_lr);
  get("isomap_landmarks", p.isomap_landmarks);
  get("isomap_neighbours", p.isomap_neighbours);
  if (j.contains("instance_weight")) get("instance_weight", p.instance_weight);
  if (j.contains("temporal_window")) get("temporal_window", p.temporal_window);
  checkHlmLevers(p);
  return p;
}

void checkHlmLevers(const HlmPreset& p) {
  if (!(p.instance_weight >= 0.0)) fail("model config: field 'instance_weight' = {} (want >= 0)", p.instance_weight);
  if (p.temporal_window < 0 || p.temporal_window == 1)
    fail("model config: field 'temporal_window' = {} (want 0 = off, or >= 2 decisions)", p.temporal_window);
}

learn::LatentEncoderManifest hlmEncoderManifest(const HlmPreset& preset, uint64_t seed, bool smog) {
  learn::LatentEncoderManifest m;
  m.width = preset.width;
  m.height = preset.height;
  m.resnet_width = preset.resnet_width;
  m.hidden = preset.hidden;
  m.dimension = 128;
  m.predictor = smog;
  m.seed = seed;
  return m;
}

}  // namespace navbench::feudalnav
