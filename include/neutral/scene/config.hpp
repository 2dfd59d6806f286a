#pragma once
// Scene files: YAML read with yaml-cpp, overridden by --set KEY=VALUE, checked against a
// schema in which every key is declared once with its type, default, range and help line.
// Any breach (unknown key, wrong type, value out of range, malformed file) is one ConfigError
// naming the file, line and column (or the --set argument) and the rule broken.
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "neutral/core/range.hpp"

namespace nc {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Table: a list of maps, checked by the scene that declares it (SceneFile::fail_at for marks).
enum class KeyType { Number, Integer, String, Bool, Table };

// A key's range (Range: min, max, min_inclusive, max_inclusive) applies to numbers and integers.
struct KeySpec : Range {
  KeySpec(std::string path_, KeyType type_) : path(std::move(path_)), type(type_) {}
  std::string path;            // dotted, e.g. "wall.e_w"
  KeyType type = KeyType::Number;
  bool list_allowed = false;   // a list of values is accepted (the scene runs each)
  bool list_only = false;      // must be a list
  std::vector<std::string> choices;  // for strings
  std::string choice_noun;           // what the choices are ("a parameter of problem X"), for messages
  std::string default_text;          // empty: required
  std::string help;
  std::string rule() const;          // "0 <= e_w <= 1", "one of chebyshev, fd", ...
};

// The two key shapes most scenes declare: a number > 0, and an integer in [min, max].
// An empty default_text makes the key required.
KeySpec positive_key(const std::string& path, const std::string& default_text, const std::string& help);
KeySpec integer_key(const std::string& path, const std::string& default_text, int min, int max, const std::string& help);

// A parsed scene: the YAML tree after --set, and where each overridden path came from.
struct SceneFile {
  std::string path;
  YAML::Node root;
  std::map<std::string, std::string> overridden;  // dotted path -> "--set PATH=VALUE"
  std::vector<KeySpec> schema;                     // the keys the file was validated against

  // "FILE:LINE:COL" of the node at `path` (or of its nearest ancestor), or the --set argument.
  std::string where(const std::string& path) const;
  [[noreturn]] void fail(const std::string& path, const std::string& message) const;
  // An error at a node found by the caller (inside a Table); `label` names it in the message.
  [[noreturn]] void fail_at(const YAML::Node& node, const std::string& message) const;

  // Typed reads of validated keys; nullopt when absent.
  std::optional<YAML::Node> find(const std::string& path) const;
  double number(const std::string& path, double fallback) const;
  int integer(const std::string& path, int fallback) const;
  std::string string(const std::string& path, const std::string& fallback) const;
  bool boolean(const std::string& path, bool fallback) const;
  std::vector<double> numbers(const std::string& path, const std::vector<double>& fallback) const;
  // The same reads, absent keys taking the default `schema` declares for them, so that each
  // default is written once, in its KeySpec. Reading a key the schema does not declare, or an
  // absent key whose default is not a value (required, or "(to - from)/40"), is a programmer
  // error (std::logic_error).
  double number(const std::string& path) const;
  int integer(const std::string& path) const;
  std::string string(const std::string& path) const;
  bool boolean(const std::string& path) const;
  std::vector<double> numbers(const std::string& path) const;
};

// Reads the file and applies the overrides ("a.b.c=value", value in YAML syntax). Refused
// (ConfigError, with line and column): a file that is not a regular file or pipe or is larger
// than 1 MiB, malformed YAML, a second YAML document, a key that is not a plain name (a list
// or map as key, an empty key, a key with a '.': write nested maps), a key given twice in one
// map, nesting deeper than 16 levels, more than 100000 values (aliases counted each time).
// An override whose path runs through a value (--set wall.e_w.0=1), has an empty part or an
// unusable value is refused naming the --set argument.
SceneFile load_scene_file(const std::string& path, const std::vector<std::string>& overrides);

// The scalar readings every key uses, in validation and in the run alike (so what validates
// is what runs). An integer is decimal digits with an optional sign and no leading zero
// ("48", "-3", "0"; not "48.0", "1e2", "064", "0x30"); a number is what yaml-cpp reads as a
// finite double.
bool parse_integer(const std::string& text, long long& value);
bool parse_number(const YAML::Node& node, double& value);

// " (did you mean 'x'?)" for the candidate closest to `word` if it is close (edit distance
// small against the length, or the same last dotted part), else "".
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates);

// Checks every key in the tree against the schema: declared, typed, in range.
void validate(const SceneFile& file, const std::vector<KeySpec>& schema);

}  // namespace nc
