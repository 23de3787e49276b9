#include "agents/feudalnav/FeudalNavManifest.h"

#include "core/AtomicFile.h"
#include "core/Error.h"
#include "core/Json.h"

#include <fstream>
#include <sstream>

namespace navbench::feudalnav {

namespace {

constexpr const char* kKind = "feudalnav";
constexpr int kFormat = 1;
// The keys of the file, in the order they are written.
const std::vector<std::string> kKeys = {"kind", "format", "preset", "hlm", "waynets", "worker", "goal", "goal_calibration",
                             "agent_default", "deviations_from_paper", "data", "git_revision", "provenance"};

}  // namespace

std::string feudalNavManifestText(const FeudalNavManifest& m) {
  nlohmann::ordered_json j;
  j["kind"] = kKind;
  j["format"] = kFormat;
  j["preset"] = m.preset;
  j["hlm"] = m.hlm;
  j["waynets"] = m.waynets;
  j["worker"] = m.worker;
  j["goal"] = nlohmann::ordered_json(goalConfigJson(m.goal));
  j["goal_calibration"] = m.goal_calibration;
  j["agent_default"] = m.agent_default;
  j["deviations_from_paper"] = m.deviations_from_paper;
  j["data"] = {{"demos", m.demos},
               {"manifest_fnv1a64", m.demos_manifest_fnv1a64},
               {"held_out_homes", m.held_out_homes}};
  j["git_revision"] = m.git_revision;
  j["provenance"] = m.provenance;
  for (const auto& [key, value] : m.extras.items()) j[key] = value;
  return j.dump(2) + "\n";
}

FeudalNavManifest parseFeudalNavManifest(const std::string& text, const std::string& source) {
  const JsonDoc doc = parseJson(text, source);
  const JsonField root = doc.root();
  if (!root.isObject()) root.failType("an object");
  const std::string kind = root.at("kind").asString();
  if (kind != kKind) fail("'{}' is not a FeudalNav model (kind '{}')", source, kind);
  const int format = root.at("format").asInt(1, 1000);
  if (format != kFormat) fail("{}: format {} is not {} (made by another navbench)", source, format, kFormat);
  FeudalNavManifest m;
  m.preset = root.stringOr("preset", "");
  m.hlm = root.at("hlm").asString();
  m.worker = root.at("worker").asString();
  m.goal_calibration = root.stringOr("goal_calibration", m.goal_calibration);
  try {
    m.goal = goalConfigFromJson(root.at("goal").raw());
  } catch (const nlohmann::json::exception& e) {
    root.at("goal").fail(e.what());
  }
  const nlohmann::ordered_json all = nlohmann::ordered_json::parse(text);
  m.waynets = all.value("waynets", nlohmann::ordered_json::object());
  m.agent_default = all.value("agent_default", m.agent_default);
  m.deviations_from_paper = all.value("deviations_from_paper", nlohmann::ordered_json::object());
  if (const auto data = root.find("data")) {
    m.demos = data->stringOr("demos", "");
    m.demos_manifest_fnv1a64 = data->stringOr("manifest_fnv1a64", "none");
    if (const auto homes = data->find("held_out_homes"))
      for (const JsonField& h : *homes) m.held_out_homes.push_back(h.asString());
  }
  m.git_revision = root.stringOr("git_revision", "unknown");
  m.provenance = all.value("provenance", nlohmann::ordered_json::object());
  m.extras = unknownMembers(all, kKeys);
  return m;
}

FeudalNavManifest readFeudalNavManifest(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("FeudalNav model '{}' cannot be read", path);
  std::stringstream ss;
  ss << in.rdbuf();
  return parseFeudalNavManifest(ss.str(), path);
}

void writeFeudalNavManifest(const std::string& path, const FeudalNavManifest& m) {
  writeFileAtomic(path, feudalNavManifestText(m));
}

}  // namespace navbench::feudalnav
