#include "core/Json.h"

#include <cmath>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace navbench {

namespace {

// 2^63 and 2^64 as doubles (exact): the bounds a float must stay below
// before it may be converted to int64_t / uint64_t.
constexpr double kTwo63 = 9223372036854775808.0;
constexpr double kTwo64 = 18446744073709551616.0;

std::string prefixOf(const std::string& source) { return source.empty() ? std::string() : source + ": "; }

}  // namespace

// ---------------------------------------------------------------- documents

JsonDoc::JsonDoc(nlohmann::json value, std::string source) : value_(std::move(value)), source_(std::move(source)) {}

JsonField JsonDoc::root() const& { return JsonField(value_, source_); }

JsonDoc parseJson(const std::string& text, const std::string& source_name) {
  try {
    return JsonDoc(nlohmann::json::parse(text), source_name);
  } catch (const nlohmann::json::parse_error& e) {
    throw JsonParseError(fmt::format("{}malformed JSON at byte {}: {}", prefixOf(source_name), e.byte, e.what()),
                         e.byte, e.what());
  } catch (const nlohmann::json::exception& e) {  // e.g. a number too large for a double
    throw JsonParseError(fmt::format("{}malformed JSON: {}", prefixOf(source_name), e.what()), 0, e.what());
  }
}

JsonDoc readJsonFile(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) fail("{}: no such file", path);
  if (std::filesystem::is_directory(status)) fail("{}: is a directory, not a JSON file", path);
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("{}: cannot open for reading", path);
  std::stringstream text;
  text << in.rdbuf();
  if (in.bad()) fail("{}: read failed", path);
  return parseJson(text.str(), path);
}

std::string memberText(const nlohmann::ordered_json& all, const char* key) {
  return all.contains(key) ? all[key].dump() : std::string("{}");
}

nlohmann::ordered_json unknownMembers(const nlohmann::ordered_json& all, const std::vector<std::string>& known) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  for (const auto& [key, v] : all.items())
    if (std::find(known.begin(), known.end(), key) == known.end()) out[key] = v;
  return out;
}

nlohmann::ordered_json memberValue(const std::string& text, const std::string& what) {
  try {
    return nlohmann::ordered_json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    fail("{} is not JSON text: {}", what, e.what());
  }
}

// ---------------------------------------------------------------- fields

JsonField::JsonField(const nlohmann::json& value, std::string source, std::string path)
    : j_(&value), source_(std::move(source)), path_(std::move(path)) {}

JsonField JsonField::renamed(std::string source, std::string path) const {
  return JsonField(*j_, std::move(source), std::move(path));
}

std::string JsonField::prefix() const { return prefixOf(source_); }

std::string JsonField::where() const {
  return path_.empty() ? prefix() + "top level" : fmt::format("{}field '{}'", prefix(), path_);
}

std::string JsonField::typeName() const {
  switch (j_->type()) {
    case nlohmann::json::value_t::null: return "null";
    case nlohmann::json::value_t::boolean: return "a boolean";
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned:
    case nlohmann::json::value_t::number_float: return "a number";
    case nlohmann::json::value_t::string: return "a string";
    case nlohmann::json::value_t::array: return "an array";
    case nlohmann::json::value_t::object: return "an object";
    default: return std::string("a ") + j_->type_name();
  }
}

void JsonField::fail(const std::string& problem) const { throw Error(where() + " " + problem); }

void JsonField::failType(const char* expected) const { fail(fmt::format("is {}, expected {}", typeName(), expected)); }

void JsonField::failRange(const std::string& lo, const std::string& hi) const {
  fail(fmt::format("= {}: not an integer in [{}, {}]", j_->dump(), lo, hi));
}

void JsonField::requireObject() const {
  if (!j_->is_object()) failType("an object");
}

JsonField JsonField::at(const std::string& key) const {
  requireObject();
  const std::string child = path_.empty() ? key : path_ + "." + key;
  const auto it = j_->find(key);
  if (it == j_->end()) navbench::fail("{}missing field '{}'", prefix(), child);
  return JsonField(*it, source_, child);
}

JsonField JsonField::at(std::size_t index) const {
  if (!j_->is_array()) failType("an array");
  const std::string child = fmt::format("{}[{}]", path_, index);
  if (index >= j_->size()) navbench::fail("{}missing field '{}' (array of {})", prefix(), child, j_->size());
  return JsonField((*j_)[index], source_, child);
}

std::optional<JsonField> JsonField::find(const std::string& key) const {
  requireObject();
  if (!j_->contains(key)) return std::nullopt;
  return at(key);
}

bool JsonField::has(const std::string& key) const { return j_->is_object() && j_->contains(key); }

std::size_t JsonField::size() const {
  if (!j_->is_array() && !j_->is_object()) failType("an array");
  return j_->size();
}

JsonField::Iterator JsonField::begin() const {
  if (!j_->is_array()) failType("an array");
  return Iterator(this, 0);
}

JsonField::Iterator JsonField::end() const {
  if (!j_->is_array()) failType("an array");
  return Iterator(this, j_->size());
}

// ---------------------------------------------------------------- getters

std::string JsonField::asString() const {
  if (!j_->is_string()) failType("a string");
  return j_->get_ref<const std::string&>();
}

bool JsonField::asBool() const {
  if (!j_->is_boolean()) failType("a boolean");
  return j_->get<bool>();
}

double JsonField::asDouble(bool require_finite) const {
  if (!j_->is_number()) failType("a number");
  const double v = j_->get<double>();
  if (require_finite && !std::isfinite(v)) fail(fmt::format("= {}: not a finite number", v));
  return v;
}

int64_t JsonField::asInt64(int64_t lo, int64_t hi) const {
  if (!j_->is_number()) failType("a number");
  int64_t v = 0;
  bool ok = true;
  if (j_->is_number_unsigned()) {
    const uint64_t u = j_->get<uint64_t>();
    ok = u <= static_cast<uint64_t>(std::numeric_limits<int64_t>::max());
    if (ok) v = static_cast<int64_t>(u);
  } else if (j_->is_number_integer()) {
    v = j_->get<int64_t>();
  } else {
    const double d = j_->get<double>();
    ok = std::isfinite(d) && d == std::trunc(d) && d >= -kTwo63 && d < kTwo63;
    if (ok) v = static_cast<int64_t>(d);
  }
  if (!ok || v < lo || v > hi) failRange(std::to_string(lo), std::to_string(hi));
  return v;
}

uint64_t JsonField::asUint64(uint64_t lo, uint64_t hi) const {
  if (!j_->is_number()) failType("a number");
  uint64_t v = 0;
  bool ok = true;
  if (j_->is_number_unsigned()) {
    v = j_->get<uint64_t>();
  } else if (j_->is_number_integer()) {
    const int64_t i = j_->get<int64_t>();
    ok = i >= 0;
    if (ok) v = static_cast<uint64_t>(i);
  } else {
    const double d = j_->get<double>();
    ok = std::isfinite(d) && d == std::trunc(d) && d >= 0.0 && d < kTwo64;
    if (ok) v = static_cast<uint64_t>(d);
  }
  if (!ok || v < lo || v > hi) failRange(std::to_string(lo), std::to_string(hi));
  return v;
}

int JsonField::asInt(int lo, int hi) const { return static_cast<int>(asInt64(lo, hi)); }

std::size_t JsonField::asSize(std::size_t lo, std::size_t hi) const {
  return static_cast<std::size_t>(asUint64(lo, hi));
}

// ---------------------------------------------------------------- optional members

std::string JsonField::stringOr(const std::string& key, const std::string& def) const {
  requireObject();
  return has(key) ? at(key).asString() : def;
}

bool JsonField::boolOr(const std::string& key, bool def) const {
  requireObject();
  return has(key) ? at(key).asBool() : def;
}

double JsonField::doubleOr(const std::string& key, double def) const {
  requireObject();
  return has(key) ? at(key).asDouble() : def;
}

int JsonField::intOr(const std::string& key, int def, int lo, int hi) const {
  requireObject();
  return has(key) ? at(key).asInt(lo, hi) : def;
}

int64_t JsonField::int64Or(const std::string& key, int64_t def, int64_t lo, int64_t hi) const {
  requireObject();
  return has(key) ? at(key).asInt64(lo, hi) : def;
}

uint64_t JsonField::uint64Or(const std::string& key, uint64_t def, uint64_t lo, uint64_t hi) const {
  requireObject();
  return has(key) ? at(key).asUint64(lo, hi) : def;
}

}  // namespace navbench
