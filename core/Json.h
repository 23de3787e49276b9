#pragma once
// The one JSON reader for user files: parse errors name the file and the
// position, field errors name the file and the full field path
// ("FILE: missing field 'goals[0].rotation'", "FILE: field 'steps' = 1e+300:
// not an integer in [0, 2147483647]"). Every getter checks the JSON type, and
// the integer getters check the range, so no user value reaches an
// out-of-range conversion. All errors are navbench::Error.
//
// The only header in core/ that includes nlohmann-json; the rest of core stays
// free of it.
#include "core/Error.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>
#include <type_traits>

namespace navbench {

class JsonField;

/// A parsed JSON document and the name of where it came from (a file path,
/// or "" for text without one); owns the value every JsonField of it views.
class JsonDoc {
 public:
  /// Wraps an already parsed value; `source` prefixes every error message.
  JsonDoc(nlohmann::json value, std::string source);
  /// A view of the whole document (path ""). The view points into this
  /// document, so it must not outlive it; views of a temporary are refused.
  JsonField root() const&;
  JsonField root() && = delete;
  /// The parsed value.
  const nlohmann::json& json() const { return value_; }
  /// The source name given at parse time.
  const std::string& source() const { return source_; }

 private:
  nlohmann::json value_;
  std::string source_;
};

/// A syntax error (or a number too large for a double) in JSON text. what():
/// "SOURCE: malformed JSON at byte B: <nlohmann's message, which holds the
/// line and column>", or "SOURCE: malformed JSON: <message>" when the
/// position is unknown.
class JsonParseError : public Error {
 public:
  JsonParseError(const std::string& message, std::size_t byte, std::string detail)
      : Error(message), byte_(byte), detail_(std::move(detail)) {}
  /// 1-based index of the byte at which parsing stopped; 0 when unknown.
  std::size_t byte() const { return byte_; }
  /// nlohmann's own message (exception id, line, column, what was expected).
  const std::string& detail() const { return detail_; }

 private:
  std::size_t byte_;
  std::string detail_;
};

/// Parses `text`. Throws JsonParseError (a navbench::Error) naming
/// `source_name` and the position on malformed text; an empty source name
/// leaves the "SOURCE: " prefix out of every message.
JsonDoc parseJson(const std::string& text, const std::string& source_name);

/// Reads and parses the file at `path` (the path is the source name). Throws
/// navbench::Error naming the file when it is missing, unreadable or a
/// directory, and JsonParseError when it is not JSON.
JsonDoc readJsonFile(const std::string& path);

/// A read-only view of one value inside a JsonDoc, with the source name and
/// the path that led to it ("" for the top level, "a.b", "a.list[3]"). Copy
/// freely; it must not outlive the document. Error messages read
/// "SOURCE: field 'PATH' ..." (or "SOURCE: top level ..." for path "").
class JsonField {
 public:
  /// A view of `value`, named `source` in errors, at `path` ("" = top level).
  /// For callers that want another prefix than the file name (e.g.
  /// "FILE: episode 'X'") or a path relative to some inner value.
  JsonField(const nlohmann::json& value, std::string source, std::string path = "");

  // --- where
  /// The source name: the prefix of every error message ("" for none).
  const std::string& source() const { return source_; }
  /// The field path of this value ("" for the top level, "a.list[3]").
  const std::string& path() const { return path_; }
  /// The underlying value, for what the getters do not cover (e.g. dump()).
  const nlohmann::json& raw() const { return *j_; }
  /// The same value with another source name and path; for messages relative
  /// to an inner value (e.g. `episodes[3]` renamed "FILE: episode 'X'", path "").
  JsonField renamed(std::string source, std::string path = "") const;

  // --- navigation
  /// Member `key` of this object. Errors: "SOURCE: missing field 'PATH.key'",
  /// or a wrong-type error when this is not an object.
  JsonField at(const std::string& key) const;
  /// Element `index` of this array. Errors: "SOURCE: missing field
  /// 'PATH[index]' (array of N)", or a wrong-type error when not an array.
  JsonField at(std::size_t index) const;
  /// Member `key` when present (even if null), nullopt when absent; a
  /// wrong-type error when this is not an object.
  std::optional<JsonField> find(const std::string& key) const;
  /// True when this is an object holding `key` (a null value counts);
  /// false when absent or when this is not an object.
  bool has(const std::string& key) const;
  /// Elements of an array or members of an object; a wrong-type error
  /// ("... is a number, expected an array") for anything else.
  std::size_t size() const;

  // --- type tests: never throw
  /// JSON null.
  bool isNull() const { return j_->is_null(); }
  /// true or false.
  bool isBool() const { return j_->is_boolean(); }
  /// Any number, integral or not.
  bool isNumber() const { return j_->is_number(); }
  /// A number written without fraction or exponent ("7", not "7.0").
  bool isInteger() const { return j_->is_number_integer(); }
  /// A string.
  bool isString() const { return j_->is_string(); }
  /// An array.
  bool isArray() const { return j_->is_array(); }
  /// An object.
  bool isObject() const { return j_->is_object(); }
  /// "null", "a boolean", "a number", "a string", "an array", "an object".
  std::string typeName() const;

  // --- typed getters: wrong type -> "SOURCE: field 'PATH' is a string, expected a number"
  /// The string (a number is not converted: "... is a number, expected a string").
  std::string asString() const;
  /// The boolean (0/1 and "true" are refused: "... is a number, expected a boolean").
  bool asBool() const;
  /// The number as a double. With `require_finite` (the default) NaN and
  /// +-inf are refused ("... = nan: not a finite number"); parsed JSON text
  /// never holds them, but a value built in code may.
  double asDouble(bool require_finite = true) const;
  /// Integer getters (asInt, asInt64, asUint64): accept an integral JSON number (or a float with an
  /// integral value, e.g. 7.0) inside [lo, hi]; anything else, e.g. 3.5,
  /// 1e300 or -1 for [0, hi], throws "SOURCE: field 'PATH' = 1e+300: not an
  /// integer in [lo, hi]". No out-of-range conversion ever happens.
  int asInt(int lo = std::numeric_limits<int>::min(), int hi = std::numeric_limits<int>::max()) const;
  int64_t asInt64(int64_t lo = std::numeric_limits<int64_t>::min(),
                  int64_t hi = std::numeric_limits<int64_t>::max()) const;
  uint64_t asUint64(uint64_t lo = 0, uint64_t hi = std::numeric_limits<uint64_t>::max()) const;
  /// A count or index: asUint64 limited to size_t.
  std::size_t asSize(std::size_t lo = 0, std::size_t hi = std::numeric_limits<std::size_t>::max()) const;

  // --- optional members: `def` when `key` is absent; a present value
  // (null included) is type- and range-checked like at(key).asX(). A
  // wrong-type error when this is not an object.
  std::string stringOr(const std::string& key, const std::string& def) const;
  bool boolOr(const std::string& key, bool def) const;
  double doubleOr(const std::string& key, double def) const;
  int intOr(const std::string& key, int def, int lo = std::numeric_limits<int>::min(),
            int hi = std::numeric_limits<int>::max()) const;
  int64_t int64Or(const std::string& key, int64_t def, int64_t lo = std::numeric_limits<int64_t>::min(),
                  int64_t hi = std::numeric_limits<int64_t>::max()) const;
  uint64_t uint64Or(const std::string& key, uint64_t def, uint64_t lo = 0,
                    uint64_t hi = std::numeric_limits<uint64_t>::max()) const;

  // --- errors
  /// Throws "SOURCE: field 'PATH' <problem>" ("SOURCE: top level <problem>"),
  /// for checks the getters do not make ("is negative (-1)").
  [[noreturn]] void fail(const std::string& problem) const;
  /// Throws the wrong-type error "SOURCE: field 'PATH' is X, expected <expected>".
  [[noreturn]] void failType(const char* expected) const;

  // --- iteration over an array's elements, as JsonFields named PATH[i]
  /// Walks an array by index; points at the JsonField it came from, so use it
  /// in a range-for (which keeps a temporary field alive), not stored.
  class Iterator {
   public:
    Iterator(const JsonField* array, std::size_t index) : array_(array), index_(index) {}
    JsonField operator*() const { return array_->at(index_); }
    Iterator& operator++() {
      ++index_;
      return *this;
    }
    bool operator!=(const Iterator& other) const { return index_ != other.index_; }
    bool operator==(const Iterator& other) const { return index_ == other.index_; }

   private:
    const JsonField* array_;
    std::size_t index_;
  };
  /// for (JsonField e : field) ...: the elements of an array; a wrong-type
  /// error when this is not an array.
  Iterator begin() const;
  Iterator end() const;

 private:
  const nlohmann::json* j_;
  std::string source_;
  std::string path_;

  std::string where() const;  // "SOURCE: field 'PATH'" or "SOURCE: top level"
  std::string prefix() const;  // "SOURCE: " or ""
  void requireObject() const;
  [[noreturn]] void failRange(const std::string& lo, const std::string& hi) const;
};

/// `parse(field.raw())`, a navbench::Error from it renamed "SOURCE: field
/// 'PATH' is malformed: <its message>" (a sub-reader such as a preset's).
template <class Parse>
auto parsedField(const JsonField& field, Parse parse) {
  try {
    return parse(field.raw());
  } catch (const Error& e) {
    field.fail(std::string("is malformed: ") + e.what());
  }
}

// What model manifests keep whole: members handed on as JSON text, and the
// members a type does not model (notes added by hand), in the file's order.

/// `all[key]` as JSON text; "{}" when absent.
std::string memberText(const nlohmann::ordered_json& all, const char* key);
/// The members of `all` whose keys are not among `known`.
nlohmann::ordered_json unknownMembers(const nlohmann::ordered_json& all, const std::vector<std::string>& known);
/// JSON text a manifest holds as a member; `what` names the member when it
/// is not JSON (a caller's bug).
nlohmann::ordered_json memberValue(const std::string& text, const std::string& what);

/// `field` as a T with the reader's checks: an integer type must hold an
/// integral value within T's range (1e300 or 3.5 for an int is a named
/// error), a floating type a finite number, bool and std::string their own
/// type; any other T (vectors, structs) goes to nlohmann's get<T>, whose
/// errors are named by field.
template <class T>
T jsonValue(const JsonField& field) {
  if constexpr (std::is_same_v<T, bool>) {
    return field.asBool();
  } else if constexpr (std::is_integral_v<T> && std::is_signed_v<T>) {
    return static_cast<T>(field.asInt64(std::numeric_limits<T>::min(), std::numeric_limits<T>::max()));
  } else if constexpr (std::is_integral_v<T>) {
    return static_cast<T>(field.asUint64(0, std::numeric_limits<T>::max()));
  } else if constexpr (std::is_floating_point_v<T>) {
    const double v = field.asDouble();
    if (std::abs(v) > static_cast<double>(std::numeric_limits<T>::max())) field.fail("is out of range");
    return static_cast<T>(v);
  } else if constexpr (std::is_same_v<T, std::string>) {
    return field.asString();
  } else {
    try {
      return field.raw().template get<T>();
    } catch (const nlohmann::json::exception& e) {
      field.fail(e.what());
    }
  }
}

}  // namespace navbench
