#include "agents/feudalnav/WayNetManifest.h"

#include "core/AtomicFile.h"
#include "core/Error.h"
#include "core/Json.h"

#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>
#include <utility>

namespace navbench::feudalnav {

namespace {

using Ordered = nlohmann::ordered_json;

/// A member the manifest holds as JSON text, as a value.
Ordered member(const std::string& text, const char* name) {
  return memberValue(text, std::string("FeudalNav tier manifest member '") + name + "'");
}

constexpr const char* kWayNetKind = "feudalnav_waynet";
constexpr const char* kWorkerKind = "feudalnav_worker_cl";
constexpr int kFormat = 1;
// The keys of both files, in the order they are written.
const std::vector<std::string> kKeys = {"kind", "format",  "weights",      "weights_fnv1a64", "config",
                             "deviations_from_paper", "data", "figures", "git_revision", "provenance"};

/// `field`'s string through `parse` (navbench::Error for an unknown name), named likewise.
template <class Parse>
auto named(const JsonField& field, Parse parse) {
  const std::string name = field.asString();
  try {
    return parse(name);
  } catch (const Error& e) {
    field.fail(std::string("is malformed: ") + e.what());
  }
}

std::string tierText(const TierManifest& m, const char* kind, Ordered config, Ordered data) {
  Ordered j;
  j["kind"] = kind;
  j["format"] = kFormat;
  j["weights"] = m.weights;
  j["weights_fnv1a64"] = m.weights_fnv1a64;
  config["seed"] = m.seed;
  j["config"] = std::move(config);
  j["deviations_from_paper"] = member(m.deviations_from_paper, "deviations_from_paper");
  j["data"] = std::move(data);
  j["figures"] = member(m.figures, "figures");
  j["git_revision"] = m.git_revision;
  j["provenance"] = member(m.provenance, "provenance");
  const Ordered extras = member(m.extras, "extras");  // named: items() of a temporary would dangle
  for (const auto& [key, v] : extras.items()) j[key] = v;
  return j.dump(2) + "\n";
}

/// Parses a tier's manifest of `kind` (`what` names it in errors): the shared
/// members here, `typed(config, data, m)` the rest.
template <class M, class Typed>
M parseTier(const std::string& text, const std::string& source, const char* kind, const char* what, Typed typed) {
  const JsonDoc doc = parseJson(text, source);
  const JsonField root = doc.root();
  if (!root.isObject()) root.failType("an object");
  const std::string k = root.at("kind").asString();
  if (k != kind) fail("'{}' is not a {} model (kind '{}')", source, what, k);
  const int format = root.at("format").asInt(1, 1000);
  if (format != kFormat) fail("{}: format {} is not {} (made by another navbench)", source, format, kFormat);
  M m;
  m.weights = root.stringOr("weights", m.weights);
  m.weights_fnv1a64 = root.stringOr("weights_fnv1a64", m.weights_fnv1a64);
  const JsonField config = root.at("config"), data = root.at("data");
  m.seed = config.uint64Or("seed", m.seed);
  m.demos = data.stringOr("demos", m.demos);
  m.demos_manifest_fnv1a64 = data.stringOr("manifest_fnv1a64", m.demos_manifest_fnv1a64);
  m.train_decisions = static_cast<size_t>(data.uint64Or("train_decisions", 0));
  if (const auto homes = data.find("held_out_homes"))
    for (const JsonField h : *homes) m.held_out_homes.push_back(h.asString());
  typed(config, data, m);
  m.git_revision = root.stringOr("git_revision", m.git_revision);
  // What is kept whole, with its keys' order, from an order-keeping parse.
  const Ordered all = Ordered::parse(text);
  m.deviations_from_paper = memberText(all, "deviations_from_paper");
  m.figures = memberText(all, "figures");
  m.provenance = memberText(all, "provenance");
  m.extras = unknownMembers(all, kKeys).dump();
  return m;
}

std::string fileText(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("{} model '{}' cannot be read", what, path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

std::string wayNetManifestText(const WayNetManifest& m) {
  Ordered config = {{"preset", wayNetPresetJson(m.preset)}, {"input", wayNetInputName(m.input)},
                    {"mpm", mapChoiceName(m.map)},          {"channels", m.channels},
                    {"output", m.output},                   {"loss", m.loss}};
  Ordered data = {{"demos", m.demos},
                  {"manifest_fnv1a64", m.demos_manifest_fnv1a64},
                  {"hlm", m.hlm},
                  {"train_decisions", m.train_decisions},
                  {"decisions_per_epoch", m.decisions_per_epoch},
                  {"held_out_homes", m.held_out_homes}};
  return tierText(m, kWayNetKind, std::move(config), std::move(data));
}

std::string workerManifestText(const WorkerManifest& m) {
  Ordered config = {{"preset", workerPresetJson(m.preset)},
                    {"frame", {m.frame_width, m.frame_height}},
                    {"layers", m.layers},
                    {"loss", m.loss},
                    {"label", m.label}};
  Ordered data = {{"demos", m.demos},
                  {"manifest_fnv1a64", m.demos_manifest_fnv1a64},
                  {"train_decisions", m.train_decisions},
                  {"held_out_homes", m.held_out_homes}};
  return tierText(m, kWorkerKind, std::move(config), std::move(data));
}

WayNetManifest parseWayNetManifest(const std::string& text, const std::string& source) {
  return parseTier<WayNetManifest>(text, source, kWayNetKind, "WayNet", [](const JsonField& config, const JsonField& data,
                                                                           WayNetManifest& m) {
    m.preset = parsedField(config.at("preset"), wayNetPresetFromJson);
    m.input = named(config.at("input"), parseWayNetInput);
    m.map = named(config.at("mpm"), parseMapChoice);
    m.channels = config.intOr("channels", wayNetChannels(m.input), 1, 1 << 10);
    m.output = config.stringOr("output", m.output);
    m.loss = config.stringOr("loss", m.loss);
    m.hlm = data.stringOr("hlm", m.hlm);
    m.decisions_per_epoch = static_cast<size_t>(data.uint64Or("decisions_per_epoch", 0));
  });
}

WorkerManifest parseWorkerManifest(const std::string& text, const std::string& source) {
  return parseTier<WorkerManifest>(text, source, kWorkerKind, "Cl worker", [](const JsonField& config, const JsonField&,
                                                                              WorkerManifest& m) {
    m.preset = parsedField(config.at("preset"), workerPresetFromJson);
    if (const auto frame = config.find("frame")) {
      if (frame->size() != 2) frame->fail("is not [width, height]");
      m.frame_width = frame->at(0).asInt(1, 1 << 16);
      m.frame_height = frame->at(1).asInt(1, 1 << 16);
    }
    m.layers = config.stringOr("layers", m.layers);
    m.loss = config.stringOr("loss", m.loss);
    m.label = config.stringOr("label", m.label);
  });
}

WayNetManifest readWayNetManifest(const std::string& path) {
  return parseWayNetManifest(fileText(path, "WayNet"), path);
}
WorkerManifest readWorkerManifest(const std::string& path) {
  return parseWorkerManifest(fileText(path, "Cl worker"), path);
}

void writeWayNetManifest(const std::string& path, const WayNetManifest& m) {
  writeFileAtomic(path, wayNetManifestText(m));
}
void writeWorkerManifest(const std::string& path, const WorkerManifest& m) {
  writeFileAtomic(path, workerManifestText(m));
}

}  // namespace navbench::feudalnav
