#include "episodes/Dataset.h"

#include "core/Error.h"
#include "core/Json.h"

#include <nlohmann/json.hpp>
#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace navbench::episodes {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

std::string splitPath(const std::string& dir, const Split& split, const std::string& prefix) {
  return (fs::path(dir) / pathTypeName(split.path_type) /
          fmt::format("{}_{}.json.gz", prefix, difficultyName(split.difficulty)))
      .string();
}

// ---------------------------------------------------------------- writing

namespace {

ordered_json vec(const std::array<double, 3>& v) { return ordered_json::array({v[0], v[1], v[2]}); }
ordered_json quat(const std::array<double, 4>& q) {
  return ordered_json::array({q[0], q[1], q[2], q[3]});
}

}  // namespace

std::string episodesToJson(const std::vector<Episode>& episodes) {
  ordered_json list = ordered_json::array();
  for (const Episode& e : episodes) {
    ordered_json j;
    j["scene_id"] = e.scene_id;
    j["episode_id"] = e.episode_id;
    j["start_position"] = vec(e.start.position);
    j["start_rotation"] = quat(e.start.rotation);
    ordered_json goal;
    goal["position"] = vec(e.goal.position);
    goal["rotation"] = quat(e.goal.rotation);
    j["goals"] = ordered_json::array({goal});
    j["length_shortest"] = e.length_shortest;
    // Extras live under "info", which Habitat's Episode carries free-form.
    ordered_json info;
    info["path_type"] = pathTypeName(e.path_type);
    info["difficulty"] = difficultyName(e.difficulty);
    if (e.easy_start) {
      ordered_json easy;
      easy["position"] = vec(e.easy_start->position);
      easy["rotation"] = quat(e.easy_start->rotation);
      info["easy_start"] = easy;
    }
    j["info"] = info;
    list.push_back(std::move(j));
  }
  ordered_json doc;
  doc["episodes"] = std::move(list);
  return doc.dump();
}

// ---------------------------------------------------------------- reading

namespace {

// Python's json module writes NaN, Infinity and -Infinity as bare tokens, which
// are not JSON. Quote them so parsing succeeds and field validation can name
// the episode and field that hold them.
std::string quoteNonFiniteTokens(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  bool in_string = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      out += c;
      if (c == '\\' && i + 1 < text.size()) {
        out += text[++i];
      } else if (c == '"') {
        in_string = false;
      }
      continue;
    }
    if (c == '"') {
      in_string = true;
      out += c;
      continue;
    }
    bool replaced = false;
    for (const char* token : {"-Infinity", "Infinity", "NaN"}) {
      const size_t n = std::char_traits<char>::length(token);
      if (text.compare(i, n, token) == 0) {
        out += '"';
        out += token;
        out += '"';
        i += n - 1;
        replaced = true;
        break;
      }
    }
    if (!replaced) out += c;
  }
  return out;
}

// Field errors read "FILE: episode 'X': field 'goals[0].rotation' ...": each
// episode's fields are viewed with that prefix as their source and paths
// relative to the episode (JsonField::renamed).

double number(const JsonField& f) {
  if (f.isString()) {
    const std::string s = f.asString();
    if (s == "NaN") f.fail("is NaN");
    if (s == "Infinity" || s == "-Infinity") f.fail("is " + s + " (must be finite)");
  }
  return f.asDouble();  // "is a string, expected a number"
}

template <size_t N>
std::array<double, N> numbers(const JsonField& parent, const std::string& key) {
  const JsonField list = parent.at(key);
  if (!list.isArray() || list.size() != N) {
    list.fail(fmt::format("must be an array of {} numbers, got {}", N, list.raw().dump()));
  }
  std::array<double, N> out{};
  for (size_t i = 0; i < N; ++i) out[i] = number(list.at(i));
  return out;
}

std::array<double, 4> rotation(const JsonField& parent, const std::string& key) {
  const auto q = numbers<4>(parent, key);
  if (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] < 1e-12) {
    parent.at(key).fail("is a zero quaternion (expected [x, y, z, w] of unit length)");
  }
  return q;
}

StoredPose storedPose(const JsonField& obj) {
  if (!obj.isObject()) obj.fail("must be an object, got " + obj.typeName());
  StoredPose p;
  p.position = numbers<3>(obj, "position");
  p.rotation = rotation(obj, "rotation");
  return p;
}

/// `entry` is episodes[index] of `file`.
Episode parseEpisode(const JsonField& entry, size_t index, const std::string& file, const Split& split) {
  if (!entry.isObject()) {
    entry.renamed(fmt::format("{}: episode #{}", file, index), entry.path()).fail("must be an object");
  }
  Episode e;
  e.path_type = split.path_type;
  e.difficulty = split.difficulty;

  // Until the id is known the episode is named by its index.
  const JsonField unnamed = entry.renamed(fmt::format("{}: episode #{}", file, index));
  const JsonField id = unnamed.at("episode_id");
  // Habitat datasets use strings; some tools write integers.
  if (id.isString()) {
    e.episode_id = id.asString();
  } else if (id.isInteger()) {
    e.episode_id = std::to_string(id.asInt64());
  } else {
    id.fail("must be a string, got " + id.typeName());
  }
  if (e.episode_id.empty()) id.fail("is empty");
  const JsonField j = entry.renamed(fmt::format("{}: episode '{}'", file, e.episode_id));

  const JsonField scene = j.at("scene_id");
  e.scene_id = scene.asString();
  if (e.scene_id.empty()) scene.fail("is empty");

  e.start.position = numbers<3>(j, "start_position");
  e.start.rotation = rotation(j, "start_rotation");

  const JsonField goals = j.at("goals");
  if (!goals.isArray() || goals.size() == 0) goals.fail("must be a non-empty array");
  e.goal = storedPose(goals.at(0));

  const JsonField length = j.at("length_shortest");
  e.length_shortest = number(length);
  if (e.length_shortest < 0.0) length.fail(fmt::format("is negative ({})", e.length_shortest));

  // "info" is free-form in Habitat: only an object's easy_start is read.
  if (j.has("info") && j.at("info").isObject()) {
    const auto easy = j.at("info").find("easy_start");
    if (easy && !easy->isNull()) e.easy_start = storedPose(*easy);
  }
  return e;
}

// For a syntax error at byte `at`, names the episode and field it is in: the
// last "episode_id" value and the last key before that byte.
std::string syntaxErrorContext(const std::string& text, size_t at) {
  at = std::min(at, text.size());
  const std::string head = text.substr(0, at);
  std::string where;
  const size_t id_key = head.rfind("\"episode_id\"");
  if (id_key != std::string::npos) {
    size_t q1 = head.find('"', head.find(':', id_key + 12));
    const size_t q2 = q1 == std::string::npos ? q1 : head.find('"', q1 + 1);
    if (q2 != std::string::npos) where += fmt::format(" near episode '{}'", head.substr(q1 + 1, q2 - q1 - 1));
  }
  // Last key: a quoted string followed by optional spaces and a colon.
  for (size_t colon = head.rfind(':'); colon != std::string::npos && colon > 0;
       colon = head.rfind(':', colon - 1)) {
    size_t end = colon;
    while (end > 0 && std::isspace(static_cast<unsigned char>(head[end - 1]))) --end;
    if (end == 0 || head[end - 1] != '"') continue;
    const size_t begin = head.rfind('"', end - 2);
    if (begin == std::string::npos) break;
    where += fmt::format(", in field '{}'", head.substr(begin + 1, end - begin - 2));
    break;
  }
  return where;
}

}  // namespace

std::vector<Episode> episodesFromJson(const std::string& text, const std::string& file,
                                      const Split& split) {
  const std::string quoted = quoteNonFiniteTokens(text);
  const JsonDoc doc = [&] {
    try {
      return parseJson(quoted, file);
    } catch (const JsonParseError& e) {
      if (e.byte() == 0) throw;  // "FILE: malformed JSON: ..." (e.g. a number too large for a double)
      fail("{}: malformed JSON at byte {}{}: {}", file, e.byte(), syntaxErrorContext(quoted, e.byte() - 1),
           e.detail());
    }
  }();
  const JsonField root = doc.root();
  if (!root.isObject()) fail("{}: malformed dataset: top level must be an object with \"episodes\"", file);
  if (!root.has("episodes")) fail("{}: malformed dataset: field 'episodes' is missing", file);
  const JsonField list = root.at("episodes");
  if (!list.isArray()) fail("{}: malformed dataset: field 'episodes' must be an array", file);

  std::vector<Episode> out;
  out.reserve(list.size());
  std::set<std::string> seen;
  for (size_t i = 0; i < list.size(); ++i) {
    out.push_back(parseEpisode(list.at(i), i, file, split));
    if (!seen.insert(out.back().episode_id).second) {
      fail("{}: episode '{}': field 'episode_id' is duplicated (episode #{})", file,
           out.back().episode_id, i);
    }
  }
  return out;
}

// ---------------------------------------------------------------- gzip

std::string gzipCompress(const std::string& data) {
  z_stream zs{};
  // windowBits 15 + 16: gzip wrapper.
  if (deflateInit2(&zs, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK) {
    fail("gzip: deflateInit2 failed");
  }
  gz_header header{};
  header.time = 0;   // fixed mtime: byte-identical files across runs
  header.os = 255;   // "unknown": identical across platforms
  deflateSetHeader(&zs, &header);
  std::string out;
  out.resize(deflateBound(&zs, static_cast<uLong>(data.size())) + 64);
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  zs.avail_in = static_cast<uInt>(data.size());
  zs.next_out = reinterpret_cast<Bytef*>(out.data());
  zs.avail_out = static_cast<uInt>(out.size());
  const int rc = deflate(&zs, Z_FINISH);
  const size_t written = zs.total_out;
  deflateEnd(&zs);
  if (rc != Z_STREAM_END) fail("gzip: deflate failed ({})", rc);
  out.resize(written);
  return out;
}

std::string gzipDecompress(const std::string& data, const std::string& file) {
  const bool gzip = data.size() >= 2 && static_cast<unsigned char>(data[0]) == 0x1f &&
                    static_cast<unsigned char>(data[1]) == 0x8b;
  if (!gzip) return data;  // plain JSON
  std::string out;
  z_stream zs{};
  if (inflateInit2(&zs, 15 + 32) != Z_OK) fail("{}: inflateInit2 failed", file);
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  zs.avail_in = static_cast<uInt>(data.size());
  char buffer[1 << 16];
  while (true) {
    zs.next_out = reinterpret_cast<Bytef*>(buffer);
    zs.avail_out = sizeof(buffer);
    const int rc = inflate(&zs, Z_NO_FLUSH);
    out.append(buffer, sizeof(buffer) - zs.avail_out);
    if (rc == Z_STREAM_END) {
      if (zs.avail_in == 0) break;
      inflateReset(&zs);  // another gzip member follows
      continue;
    }
    if (rc == Z_BUF_ERROR) {
      inflateEnd(&zs);
      fail("{}: corrupt gzip data: truncated", file);
    }
    if (rc != Z_OK) {
      const std::string msg = zs.msg ? zs.msg : "error " + std::to_string(rc);
      inflateEnd(&zs);
      fail("{}: corrupt gzip data: {}", file, msg);
    }
    if (zs.avail_in == 0 && zs.avail_out != 0) {
      inflateEnd(&zs);
      fail("{}: corrupt gzip data: truncated", file);
    }
  }
  inflateEnd(&zs);
  return out;
}

// ---------------------------------------------------------------- files

void writeSplitFile(const std::string& path, const std::vector<Episode>& episodes) {
  const fs::path p(path);
  std::error_code ec;
  if (p.has_parent_path()) fs::create_directories(p.parent_path(), ec);
  const std::string bytes = path.size() > 3 && path.compare(path.size() - 3, 3, ".gz") == 0
                                ? gzipCompress(episodesToJson(episodes))
                                : episodesToJson(episodes);
  // Write then rename, so a reader never sees half a file.
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) fail("{}: cannot open for writing", tmp);
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!f) fail("{}: write failed", tmp);
  }
  fs::rename(tmp, path, ec);
  if (ec) fail("{}: cannot rename to {}: {}", tmp, path, ec.message());
}

std::vector<Episode> readSplitFile(const std::string& path, const Split& split) {
  std::ifstream f(path, std::ios::binary);
  if (!f) fail("{}: cannot open episode file", path);
  std::stringstream ss;
  ss << f.rdbuf();
  return episodesFromJson(gzipDecompress(ss.str(), path), path, split);
}

void writeDataset(const std::string& dir, const std::vector<Episode>& episodes) {
  for (const Split& split : kAllSplits) {
    std::vector<Episode> part;
    for (const Episode& e : episodes) {
      if (e.split() == split) part.push_back(e);
    }
    writeSplitFile(splitPath(dir, split), part);
  }
}

std::vector<std::pair<Split, std::string>> listSplitFiles(const std::string& dir) {
  std::vector<std::pair<Split, std::string>> out;
  for (const Split& split : kAllSplits) {
    const std::string path = splitPath(dir, split);
    if (fs::is_regular_file(path)) out.emplace_back(split, path);
  }
  return out;
}

std::vector<Episode> readDataset(const std::string& dir) {
  if (!fs::is_directory(dir)) fail("{}: episode dataset directory not found", dir);
  const auto files = listSplitFiles(dir);
  if (files.empty()) {
    fail("{}: no episode files found (expected {}, ... {})", dir,
         splitPath(dir, kAllSplits.front()), splitPath(dir, kAllSplits.back()));
  }
  std::vector<Episode> out;
  for (const auto& [split, path] : files) {
    auto part = readSplitFile(path, split);
    out.insert(out.end(), std::make_move_iterator(part.begin()), std::make_move_iterator(part.end()));
  }
  return out;
}

// ---------------------------------------------------------------- scenes

std::string findScenePath(const std::string& scene_id, const std::string& scene_dir) {
  const fs::path id(scene_id);
  if (id.is_absolute() && fs::is_regular_file(id)) return id.string();
  // Candidate relative paths: the id, then with leading folders dropped.
  std::vector<fs::path> relatives;
  fs::path rel = id.relative_path();
  while (!rel.empty()) {
    relatives.push_back(rel);
    auto it = rel.begin();
    if (it == rel.end() || std::next(it) == rel.end()) break;
    fs::path rest;
    for (++it; it != rel.end(); ++it) rest /= *it;
    rel = rest;
  }
  static const char* kExtensions[] = {".glb", ".gltf", ".obj", ".ply"};
  for (const fs::path& r : relatives) {
    const fs::path p = fs::path(scene_dir) / r;
    if (fs::is_regular_file(p)) return p.string();
    if (!r.has_extension()) {
      for (const char* ext : kExtensions) {
        fs::path q = p;
        q += ext;
        if (fs::is_regular_file(q)) return q.string();
      }
    }
  }
  // Matterport's layout: DIR/<name>/<name>.glb.
  const std::string stem = id.stem().string();
  if (!stem.empty()) {
    const fs::path p = fs::path(scene_dir) / stem / (stem + ".glb");
    if (fs::is_regular_file(p)) return p.string();
  }
  return "";
}

std::string resolveScenePath(const Episode& episode, const std::string& scene_dir,
                             const std::string& file) {
  const std::string found = findScenePath(episode.scene_id, scene_dir);
  if (found.empty()) {
    fail("{}: episode '{}': field 'scene_id': scene '{}' not found under {} (tried the id as a "
         "path, without its leading folders, with .glb/.gltf/.obj/.ply, and {}/<name>/<name>.glb)",
         file, episode.episode_id, episode.scene_id, scene_dir, scene_dir);
  }
  return found;
}

}  // namespace navbench::episodes
