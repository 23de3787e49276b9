// core/Json.h: the JSON reader for user files. Every error names the source
// (file) and the full field path; integer getters are type- and range-checked.
#include "core/Error.h"
#include "core/Json.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <unistd.h>

namespace navbench {
namespace {

namespace fs = std::filesystem;

const std::string kFile = "/data/run/config.json";

/// The message of the navbench::Error `f` throws; fails the test when it
/// throws nothing.
std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}

void expectHas(const std::string& msg, const std::vector<std::string>& needles) {
  for (const std::string& n : needles) EXPECT_NE(msg.find(n), std::string::npos) << "'" << n << "' not in: " << msg;
}

struct TempFile {
  fs::path path;
  explicit TempFile(const std::string& text) {
    path = fs::temp_directory_path() / ("navbench_test_json_" + std::to_string(::getpid()) + ".json");
    std::ofstream(path, std::ios::binary) << text;
  }
  ~TempFile() { fs::remove(path); }
};

TEST(Json, ReadsValuesAlongPaths) {
  const JsonDoc doc = parseJson(R"({"a": {"b": [1, 2.5, "x", true, null], "n": 7}, "s": "hi"})", kFile);
  const JsonField root = doc.root();
  EXPECT_EQ(root.path(), "");
  EXPECT_EQ(root.source(), kFile);
  EXPECT_EQ(root.at("s").asString(), "hi");
  EXPECT_EQ(root.at("a").at("n").asInt(0, 1000), 7);
  const JsonField list = root.at("a").at("b");
  EXPECT_EQ(list.path(), "a.b");
  EXPECT_EQ(list.size(), 5u);
  EXPECT_EQ(list.at(1).path(), "a.b[1]");
  EXPECT_DOUBLE_EQ(list.at(1).asDouble(), 2.5);
  EXPECT_EQ(list.at(2).asString(), "x");
  EXPECT_TRUE(list.at(3).asBool());
  EXPECT_TRUE(list.at(4).isNull());
  EXPECT_TRUE(root.has("a"));
  EXPECT_FALSE(root.has("z"));
  EXPECT_FALSE(root.at("s").has("a"));  // not an object: nothing to have
  EXPECT_FALSE(root.find("z").has_value());
  ASSERT_TRUE(root.find("s").has_value());
  EXPECT_EQ(root.find("s")->path(), "s");
  std::vector<std::string> paths;
  for (const JsonField e : list) paths.push_back(e.path());
  EXPECT_EQ(paths, (std::vector<std::string>{"a.b[0]", "a.b[1]", "a.b[2]", "a.b[3]", "a.b[4]"}));
  EXPECT_EQ(root.at("a").size(), 2u);  // an object's members
}

TEST(Json, MissingFieldsNameFileAndFullPath) {
  const JsonDoc doc = parseJson(R"({"a": {"b": {"list": [{"x": 1}, {"y": 2}]}}})", kFile);
  const JsonField root = doc.root();
  EXPECT_EQ(errorOf([&] { root.at("a").at("b").at("key"); }), kFile + ": missing field 'a.b.key'");
  EXPECT_EQ(errorOf([&] { root.at("nope"); }), kFile + ": missing field 'nope'");
  expectHas(errorOf([&] { root.at("a").at("b").at("list").at(1).at("x"); }), {kFile, "missing field 'a.b.list[1].x'"});
  expectHas(errorOf([&] { root.at("a").at("b").at("list").at(3); }), {kFile, "'a.b.list[3]'", "array of 2"});
  // Wrong container types name the field and both types.
  EXPECT_EQ(errorOf([&] { root.at("a").at("b").at("list").at("x"); }),
            kFile + ": field 'a.b.list' is an array, expected an object");
  EXPECT_EQ(errorOf([&] { root.at("a").at(0); }), kFile + ": field 'a' is an object, expected an array");
  expectHas(errorOf([&] { root.at("a").at("b").at("list").at(0).at("x").size(); }),
            {kFile, "field 'a.b.list[0].x' is a number, expected an array"});
  expectHas(errorOf([&] {
              for (const JsonField e : root.at("a")) (void)e;
            }),
            {kFile, "field 'a' is an object, expected an array"});
  // The top level is named as such.
  const JsonDoc list = parseJson("[1]", kFile);
  EXPECT_EQ(errorOf([&] { list.root().at("k"); }), kFile + ": top level is an array, expected an object");
}

TEST(Json, IntFieldIsRangeAndTypeChecked) {
  // An int field in [0, 1000]: each bad value is an error naming file, field and value.
  const struct {
    const char* value;
    const char* needle;
  } bad[] = {
      {"1e300", "= 1e+300: not an integer in [0, 1000]"},
      {"3.5", "= 3.5: not an integer in [0, 1000]"},
      {"-1", "= -1: not an integer in [0, 1000]"},
      {"1001", "= 1001: not an integer in [0, 1000]"},
      {"18446744073709551615", "= 18446744073709551615: not an integer in [0, 1000]"},
      {"-9223372036854775808", "not an integer in [0, 1000]"},
      {"\"7\"", "is a string, expected a number"},
      {"true", "is a boolean, expected a number"},
      {"null", "is null, expected a number"},
      {"[7]", "is an array, expected a number"},
      {"{}", "is an object, expected a number"},
  };
  for (const auto& b : bad) {
    const JsonDoc doc = parseJson(std::string(R"({"cfg": {"count": )") + b.value + "}}", kFile);
    const std::string msg = errorOf([&] { doc.root().at("cfg").at("count").asInt(0, 1000); });
    EXPECT_EQ(msg.rfind(kFile + ": field 'cfg.count' ", 0), 0u) << msg;
    expectHas(msg, {b.needle});
  }
  const std::vector<std::pair<std::string, int>> good{{"0", 0},    {"1000", 1000}, {"7.0", 7},
                                                       {"7", 7},    {"-0.0", 0},    {"1e3", 1000}};
  for (const auto& [text, want] : good) {
    const JsonDoc doc = parseJson(R"({"count": )" + text + "}", kFile);
    EXPECT_EQ(doc.root().at("count").asInt(0, 1000), want) << text;
  }
}

TEST(Json, WideIntegerGettersNeverConvertOutOfRange) {
  const JsonDoc doc = parseJson(
      R"({"max_u": 18446744073709551615, "max_i": 9223372036854775807, "min_i": -9223372036854775808,)"
      R"( "two63": 9223372036854775808.0, "two64": 18446744073709551616.0, "big": 1e300, "neg": -1})",
      kFile);
  const JsonField r = doc.root();
  EXPECT_EQ(r.at("max_u").asUint64(), std::numeric_limits<uint64_t>::max());
  EXPECT_EQ(r.at("max_i").asInt64(), std::numeric_limits<int64_t>::max());
  EXPECT_EQ(r.at("min_i").asInt64(), std::numeric_limits<int64_t>::min());
  EXPECT_EQ(r.at("two63").asUint64(), uint64_t{1} << 63);
  expectHas(errorOf([&] { r.at("max_u").asInt64(); }), {kFile, "'max_u'", "not an integer in"});
  expectHas(errorOf([&] { r.at("two63").asInt64(); }), {kFile, "'two63'", "not an integer in"});
  expectHas(errorOf([&] { r.at("two64").asUint64(); }), {kFile, "'two64'", "not an integer in"});
  expectHas(errorOf([&] { r.at("big").asUint64(); }), {kFile, "'big' = 1e+300"});
  expectHas(errorOf([&] { r.at("big").asSize(); }), {kFile, "'big' = 1e+300"});
  expectHas(errorOf([&] { r.at("neg").asUint64(); }),
            {kFile, "'neg' = -1: not an integer in [0, 18446744073709551615]"});
  expectHas(errorOf([&] { r.at("neg").asSize(1, 9); }), {"'neg' = -1: not an integer in [1, 9]"});
  expectHas(errorOf([&] { r.at("max_i").asInt(); }), {"'max_i'", "[-2147483648, 2147483647]"});
  EXPECT_EQ(r.at("neg").asInt(), -1);
}

TEST(Json, OtherGettersCheckTypes) {
  const JsonDoc doc = parseJson(R"({"s": "x", "n": 1.5, "b": false, "z": null})", kFile);
  const JsonField r = doc.root();
  EXPECT_EQ(errorOf([&] { r.at("n").asString(); }), kFile + ": field 'n' is a number, expected a string");
  EXPECT_EQ(errorOf([&] { r.at("s").asBool(); }), kFile + ": field 's' is a string, expected a boolean");
  EXPECT_EQ(errorOf([&] { r.at("s").asDouble(); }), kFile + ": field 's' is a string, expected a number");
  EXPECT_EQ(errorOf([&] { r.at("z").asDouble(); }), kFile + ": field 'z' is null, expected a number");
  EXPECT_FALSE(r.at("b").asBool());
  // A value built in code may hold NaN: refused unless asked otherwise.
  const nlohmann::json nan = std::numeric_limits<double>::quiet_NaN();
  const JsonField f(nan, kFile, "x.y");
  expectHas(errorOf([&] { f.asDouble(); }), {kFile, "field 'x.y'", "not a finite number"});
  EXPECT_TRUE(std::isnan(f.asDouble(/*require_finite=*/false)));
  // fail() for the caller's own checks, renamed() for another prefix.
  EXPECT_EQ(errorOf([&] { r.at("n").fail("is too large"); }), kFile + ": field 'n' is too large");
  EXPECT_EQ(errorOf([&] { r.renamed(kFile + ": episode 'e1'").at("n").fail("is odd"); }),
            kFile + ": episode 'e1': field 'n' is odd");
}

TEST(Json, DefaultsApplyOnlyWhenAbsent) {
  const JsonDoc doc =
      parseJson(R"({"opt": {"count": "7", "flag": 1, "name": 3, "big": 1e300, "ok": 12, "nul": null}})", kFile);
  const JsonField o = doc.root().at("opt");
  // Absent: the default.
  EXPECT_EQ(o.intOr("absent", 5, 0, 1000), 5);
  EXPECT_EQ(o.stringOr("absent", "d"), "d");
  EXPECT_TRUE(o.boolOr("absent", true));
  EXPECT_DOUBLE_EQ(o.doubleOr("absent", 0.25), 0.25);
  EXPECT_EQ(o.int64Or("absent", -4), -4);
  EXPECT_EQ(o.uint64Or("absent", 9), 9u);
  // Present: checked like at(key).asX(); a wrong type is never silently the default.
  EXPECT_EQ(o.intOr("ok", 5, 0, 1000), 12);
  EXPECT_EQ(errorOf([&] { o.intOr("count", 5, 0, 1000); }),
            kFile + ": field 'opt.count' is a string, expected a number");
  EXPECT_EQ(errorOf([&] { o.boolOr("flag", false); }), kFile + ": field 'opt.flag' is a number, expected a boolean");
  EXPECT_EQ(errorOf([&] { o.stringOr("name", "d"); }), kFile + ": field 'opt.name' is a number, expected a string");
  EXPECT_EQ(errorOf([&] { o.intOr("big", 5, 0, 1000); }),
            kFile + ": field 'opt.big' = 1e+300: not an integer in [0, 1000]");
  EXPECT_EQ(errorOf([&] { o.uint64Or("big", 5); }),
            kFile + ": field 'opt.big' = 1e+300: not an integer in [0, 18446744073709551615]");
  EXPECT_EQ(errorOf([&] { o.intOr("ok", 5, 0, 10); }), kFile + ": field 'opt.ok' = 12: not an integer in [0, 10]");
  expectHas(errorOf([&] { o.doubleOr("nul", 1.0); }), {"'opt.nul' is null, expected a number"});
  // On a non-object the default does not hide the mistake.
  const JsonDoc arr = parseJson(R"({"opt": [1]})", kFile);
  EXPECT_EQ(errorOf([&] { arr.root().at("opt").intOr("count", 5); }),
            kFile + ": field 'opt' is an array, expected an object");
}

TEST(Json, MalformedTextNamesSourceAndPosition) {
  const std::string msg = errorOf([&] { parseJson("{\"a\": 1,\n \"b\": }", kFile); });
  expectHas(msg, {kFile, "malformed JSON", "at byte 16", "line 2, column 7"});
  try {
    parseJson("{\"a\": 1,\n \"b\": }", kFile);
    ADD_FAILURE() << "no error";
  } catch (const JsonParseError& e) {
    EXPECT_EQ(e.byte(), 16u);  // 1-based: the closing brace
    EXPECT_NE(e.detail().find("parse error"), std::string::npos) << e.detail();
  }
  expectHas(errorOf([&] { parseJson("", kFile); }), {kFile, "malformed JSON"});
  // A number too large for a double: no position, still named.
  expectHas(errorOf([&] { parseJson("{\"a\": 1e400}", kFile); }), {kFile, "malformed JSON", "1e400"});
  // No source name: no prefix.
  EXPECT_EQ(errorOf([&] { parseJson("[", ""); }).rfind("malformed JSON at byte", 0), 0u);
  const JsonDoc anon = parseJson("{}", "");
  EXPECT_EQ(errorOf([&] { anon.root().at("k"); }), "missing field 'k'");
}

TEST(Json, FilesAreNamed) {
  {
    const TempFile file("{\"seed\": 3, \"list\": [0, 1e300]}");
    const JsonDoc doc = readJsonFile(file.path.string());
    EXPECT_EQ(doc.source(), file.path.string());
    EXPECT_EQ(doc.root().at("seed").asUint64(), 3u);
    EXPECT_EQ(errorOf([&] { doc.root().at("list").at(1).asSize(); }),
              file.path.string() + ": field 'list[1]' = 1e+300: not an integer in [0, 18446744073709551615]");
  }
  {
    const TempFile file("{\"seed\": 3,\n  \"list\": [0, 1e300");
    expectHas(errorOf([&] { readJsonFile(file.path.string()); }), {file.path.string(), "malformed JSON", "line 2"});
  }
  const std::string missing = (fs::temp_directory_path() / "navbench_test_json_no_such_file.json").string();
  EXPECT_EQ(errorOf([&] { readJsonFile(missing); }), missing + ": no such file");
  expectHas(errorOf([&] { readJsonFile(fs::temp_directory_path().string()); }),
            {fs::temp_directory_path().string(), "directory"});
}

}  // namespace
}  // namespace navbench
