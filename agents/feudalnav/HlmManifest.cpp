#include "agents/feudalnav/HlmManifest.h"

#include "core/AtomicFile.h"
#include "core/Error.h"
#include "core/Json.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace navbench::feudalnav {

namespace {

using Ordered = nlohmann::ordered_json;

/// A member the manifest holds as JSON text, as a value.
Ordered member(const std::string& text, const char* name) {
  return memberValue(text, std::string("HLM manifest member '") + name + "'");
}

constexpr const char* kKind = "feudalnav_hlm";
constexpr int kFormat = 1;
// The keys of the file, in the order they are written.
const std::vector<std::string> kKeys = {"kind",     "format", "config",      "deviations_from_paper", "data",      "clusters",
                             "stages", "imitator_r2", "git_revision", "provenance"};

}  // namespace

std::string hlmManifestText(const HlmManifest& m) {
  Ordered j;
  j["kind"] = kKind;
  j["format"] = kFormat;
  Ordered config = hlmPresetJson(m.preset);
  config["seed"] = m.seed;
  config["encoder"] = {{"arch", m.encoder_arch}, {"input", m.encoder_input}, {"feature", m.encoder_feature},
                       {"dimension", m.feature_dimension}};
  config["smog"] = {{"momentum", m.smog_momentum}, {"beta", m.smog_beta}, {"tau", m.smog_tau},
                    {"optimizer", m.smog_optimizer}};
  config["moco"] = {{"momentum", m.moco_momentum}, {"tau", m.moco_tau}, {"trained", m.moco_trained}};
  config["imitator"] = {{"layers", m.imitator_layers}, {"activation", m.imitator_activation},
                        {"loss", m.imitator_loss}, {"output", m.imitator_output}};
  if (m.mpm) config["mpm"] = mpmConfigJson(*m.mpm);
  j["config"] = config;
  j["deviations_from_paper"] = member(m.deviations_from_paper, "deviations_from_paper");
  j["data"] = {{"demos", m.demos},
               {"manifest_fnv1a64", m.demos_manifest_fnv1a64},
               {"decisions", m.decisions},
               {"train_decisions", m.train_decisions},
               {"held_out_homes", m.held_out_homes}};
  j["clusters"] = member(m.clusters, "clusters");
  if (m.cluster_alpha) j["clusters"]["alpha"] = *m.cluster_alpha;
  j["stages"] = member(m.stages, "stages");
  j["imitator_r2"] = m.imitator_r2;  // NaN dumps as null
  j["git_revision"] = m.git_revision;
  j["provenance"] = member(m.provenance, "provenance");
  const Ordered extras = member(m.extras, "extras");  // named: items() of a temporary would dangle
  for (const auto& [key, v] : extras.items()) j[key] = v;
  return j.dump(2) + "\n";
}

HlmManifest parseHlmManifest(const std::string& text, const std::string& source) {
  const JsonDoc doc = parseJson(text, source);
  const JsonField root = doc.root();
  if (!root.isObject()) root.failType("an object");
  const std::string kind = root.at("kind").asString();
  if (kind != kKind) fail("'{}' is not an HLM model (kind '{}')", source, kind);
  const int format = root.at("format").asInt(1, 1000);
  if (format != kFormat) fail("{}: format {} is not {} (made by another navbench)", source, format, kFormat);
  HlmManifest m;
  const JsonField config = root.at("config");
  m.preset = parsedField(config, hlmPresetFromJson);
  m.seed = config.uint64Or("seed", m.seed);
  // The networks' description: written by every `train hlm`, read leniently.
  if (const auto e = config.find("encoder")) {
    m.encoder_arch = e->stringOr("arch", m.encoder_arch);
    m.encoder_input = e->stringOr("input", m.encoder_input);
    m.encoder_feature = e->stringOr("feature", m.encoder_feature);
    m.feature_dimension = e->intOr("dimension", m.feature_dimension, 1, 1 << 16);
  }
  if (const auto s = config.find("smog")) {
    m.smog_momentum = s->doubleOr("momentum", m.smog_momentum);
    m.smog_beta = s->doubleOr("beta", m.smog_beta);
    m.smog_tau = s->doubleOr("tau", m.smog_tau);
    m.smog_optimizer = s->stringOr("optimizer", m.smog_optimizer);
  }
  if (const auto s = config.find("moco")) {
    m.moco_momentum = s->doubleOr("momentum", m.moco_momentum);
    m.moco_tau = s->doubleOr("tau", m.moco_tau);
    m.moco_trained = s->boolOr("trained", m.moco_trained);
  }
  if (const auto s = config.find("imitator")) {
    if (const auto layers = s->find("layers")) {
      m.imitator_layers.clear();
      for (const JsonField l : *layers) m.imitator_layers.push_back(l.asInt(1, 1 << 20));
    }
    m.imitator_activation = s->stringOr("activation", m.imitator_activation);
    m.imitator_loss = s->stringOr("loss", m.imitator_loss);
    m.imitator_output = s->stringOr("output", m.imitator_output);
  }
  if (const auto mpm = config.find("mpm")) m.mpm = parsedField(*mpm, mpmConfigFromJson);
  const JsonField data = root.at("data");
  m.demos = data.stringOr("demos", m.demos);
  m.demos_manifest_fnv1a64 = data.stringOr("manifest_fnv1a64", m.demos_manifest_fnv1a64);
  m.decisions = static_cast<size_t>(data.uint64Or("decisions", 0));
  m.train_decisions = static_cast<size_t>(data.uint64Or("train_decisions", 0));
  for (const JsonField h : data.at("held_out_homes")) m.held_out_homes.push_back(h.asString());
  if (const auto clusters = root.find("clusters"))
    if (const auto alpha = clusters->find("alpha")) m.cluster_alpha = alpha->asDouble();
  if (const auto r2 = root.find("imitator_r2"))
    m.imitator_r2 = r2->isNull() ? std::numeric_limits<double>::quiet_NaN() : r2->asDouble();
  m.git_revision = root.stringOr("git_revision", m.git_revision);
  // What is kept whole, with its keys' order, from an order-keeping parse.
  const Ordered all = Ordered::parse(text);
  m.deviations_from_paper = memberText(all, "deviations_from_paper");
  m.clusters = memberText(all, "clusters");
  m.stages = memberText(all, "stages");
  m.provenance = memberText(all, "provenance");
  m.extras = unknownMembers(all, kKeys).dump();
  return m;
}

HlmManifest readHlmManifest(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("HLM model '{}' cannot be read", path);
  std::stringstream ss;
  ss << in.rdbuf();
  return parseHlmManifest(ss.str(), path);
}

void writeHlmManifest(const std::string& path, const HlmManifest& m) { writeFileAtomic(path, hlmManifestText(m)); }

}  // namespace navbench::feudalnav
