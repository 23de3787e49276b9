#include "agents/bc/BcManifest.h"

#include "core/AtomicFile.h"
#include "core/Error.h"
#include "core/Json.h"

#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace navbench::bc {

namespace {

using Ordered = nlohmann::ordered_json;

/// A member the manifest holds as JSON text, as a value.
Ordered member(const std::string& text, const char* name) {
  return memberValue(text, std::string("BC manifest member '") + name + "'");
}

constexpr int kFormat = 1;
// The keys of the file, in the order they are written.
const std::vector<std::string> kKeys = {"kind",           "format",         "config",          "encoder",
                             "weights_fnv1a64", "deviations_from_paper", "data",    "history",
                             "train_accuracy", "held_out_accuracy", "train_seconds", "resumed",
                             "resumed_from_epoch", "git_revision", "provenance",   "seconds_this_session"};

/// A number that may be null (a NaN when written).
double numberOrNull(const JsonField& f) {
  return f.isNull() ? std::numeric_limits<double>::quiet_NaN() : f.asDouble();
}

}  // namespace

std::string bcManifestText(const BcManifest& m) {
  Ordered j;
  j["kind"] = bcKindName(m.kind);
  j["format"] = kFormat;
  Ordered config = bcPresetJson(m.preset);
  config["seed"] = m.seed;
  if (m.map) config["map"] = metricMapConfigJson(*m.map);
  config["feature_dim"] = m.feature_dim;
  config["inflection_coefficient"] = m.inflection_coefficient;
  j["config"] = config;
  j["encoder"] = {{"hlm", m.encoder_hlm},
                  {"name", m.encoder_name},
                  {"frozen", m.encoder_frozen},
                  {"weights_fnv1a64", m.encoder_weights_fnv1a64},
                  {"note", m.encoder_note}};
  j["weights_fnv1a64"] = m.weights_fnv1a64;
  j["deviations_from_paper"] = member(m.deviations_from_paper, "deviations_from_paper");
  j["data"] = {{"demos", m.demos},
               {"manifest_fnv1a64", m.demos_manifest_fnv1a64},
               {"trajectories", m.trajectories},
               {"steps", m.steps},
               {"train_trajectories", m.train_trajectories},
               {"held_out_trajectories", m.held_out_trajectories}};
  j["history"] = Ordered::array();
  for (const BcEpoch& e : m.history)  // NaN dumps as null
    j["history"].push_back({{"epoch", e.epoch}, {"loss", e.loss}, {"seconds", e.seconds}, {"val_loss", e.val_loss}});
  j["train_accuracy"] = m.train_accuracy;
  j["held_out_accuracy"] = m.held_out_accuracy;
  j["train_seconds"] = m.train_seconds;
  j["resumed"] = m.resumed;
  if (m.resumed_from_epoch) j["resumed_from_epoch"] = *m.resumed_from_epoch;
  j["git_revision"] = m.git_revision;
  j["provenance"] = member(m.provenance, "provenance");
  j["seconds_this_session"] = m.seconds_this_session;
  const Ordered extras = member(m.extras, "extras");  // named: items() of a temporary would dangle
  for (const auto& [key, v] : extras.items()) j[key] = v;
  return j.dump(2) + "\n";
}

BcManifest parseBcManifest(const std::string& text, const std::string& source) {
  const JsonDoc doc = parseJson(text, source);
  const JsonField root = doc.root();
  if (!root.isObject()) root.failType("an object");
  BcManifest m;
  const JsonField kind = root.at("kind");
  const std::string kind_name = kind.asString();
  try {
    m.kind = parseBcKind(kind_name);
  } catch (const Error&) {
    fail("'{}' is not a BC model (kind '{}')", source, kind_name);
  }
  const int format = root.at("format").asInt(1, 1000);
  if (format != kFormat) fail("{}: format {} is not {} (made by another navbench)", source, format, kFormat);
  const JsonField config = root.at("config");
  m.preset = parsedField(config, bcPresetFromJson);
  m.seed = config.uint64Or("seed", m.seed);
  if (m.kind == BcKind::MetricMap) m.map = parsedField(config.at("map"), metricMapConfigFromJson);
  m.feature_dim = config.at("feature_dim").asInt(1, 1 << 16);
  m.inflection_coefficient = config.doubleOr("inflection_coefficient", m.inflection_coefficient);
  const JsonField encoder = root.at("encoder");
  m.encoder_hlm = encoder.at("hlm").asString();
  m.encoder_name = encoder.stringOr("name", m.encoder_name);
  m.encoder_frozen = encoder.boolOr("frozen", m.encoder_frozen);
  m.encoder_weights_fnv1a64 = encoder.at("weights_fnv1a64").asString();
  m.encoder_note = encoder.stringOr("note", m.encoder_note);
  m.weights_fnv1a64 = root.stringOr("weights_fnv1a64", m.weights_fnv1a64);
  if (const auto data = root.find("data")) {
    m.demos = data->stringOr("demos", m.demos);
    m.demos_manifest_fnv1a64 = data->stringOr("manifest_fnv1a64", m.demos_manifest_fnv1a64);
    m.trajectories = static_cast<size_t>(data->uint64Or("trajectories", 0));
    m.steps = static_cast<size_t>(data->uint64Or("steps", 0));
    m.train_trajectories = static_cast<size_t>(data->uint64Or("train_trajectories", 0));
    m.held_out_trajectories = static_cast<size_t>(data->uint64Or("held_out_trajectories", 0));
  }
  if (const auto history = root.find("history"))
    for (const JsonField e : *history)
      m.history.push_back({e.at("epoch").asInt(0, 1 << 30), numberOrNull(e.at("loss")), e.at("seconds").asDouble(),
                           numberOrNull(e.at("val_loss"))});
  if (const auto f = root.find("train_accuracy")) m.train_accuracy = numberOrNull(*f);
  if (const auto f = root.find("held_out_accuracy")) m.held_out_accuracy = numberOrNull(*f);
  m.train_seconds = root.doubleOr("train_seconds", m.train_seconds);
  m.resumed = root.boolOr("resumed", m.resumed);
  if (const auto f = root.find("resumed_from_epoch")) m.resumed_from_epoch = f->asInt(0, 1 << 30);
  m.git_revision = root.stringOr("git_revision", m.git_revision);
  m.seconds_this_session = root.doubleOr("seconds_this_session", m.seconds_this_session);
  // What is kept whole, with its keys' order, from an order-keeping parse.
  const Ordered all = Ordered::parse(text);
  m.deviations_from_paper = memberText(all, "deviations_from_paper");
  m.provenance = memberText(all, "provenance");
  m.extras = unknownMembers(all, kKeys).dump();
  return m;
}

BcManifest readBcManifest(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("BC model '{}' cannot be read", path);
  std::stringstream ss;
  ss << in.rdbuf();
  return parseBcManifest(ss.str(), path);
}

void writeBcManifest(const std::string& path, const BcManifest& m) { writeFileAtomic(path, bcManifestText(m)); }

}  // namespace navbench::bc
