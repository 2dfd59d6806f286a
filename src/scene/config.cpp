#include "neutral/scene/config.hpp"

#include <yaml-cpp/depthguard.h>

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

namespace nc {
namespace {

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::stringstream ss(path);
  std::string item;
  while (std::getline(ss, item, '.')) parts.push_back(item);
  return parts;
}

std::string mark_text(const std::string& file, const YAML::Mark& m) {
  if (m.line < 0) return file;
  return file + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

// A value or key as it appears in a one-line message: control bytes shown as '?', long text cut.
std::string shown(const std::string& text) {
  std::string out;
  for (unsigned char c : text) out += c < 0x20 || c == 0x7f ? '?' : static_cast<char>(c);
  return out.size() > 60 ? out.substr(0, 57) + "..." : out;
}

std::string last_part(const std::string& path) { return path.substr(path.rfind('.') + 1); }

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

constexpr int kMaxDepth = 16;
constexpr long kMaxValues = 100000;
constexpr std::streamsize kMaxFileBytes = 1 << 20;

// The structural rules of a scene tree (see load_scene_file), reported through `fail`.
template <class Fail>
void check_tree(const YAML::Node& node, int depth, long& count, const Fail& fail) {
  if (++count > kMaxValues) fail(node.Mark(), "more than " + std::to_string(kMaxValues) + " values (aliases counted at each use)");
  if (depth > kMaxDepth) fail(node.Mark(), "nested more than " + std::to_string(kMaxDepth) + " levels deep");
  if (node.IsSequence()) {
    for (size_t i = 0; i < node.size(); ++i) check_tree(node[i], depth + 1, count, fail);
  } else if (node.IsMap()) {
    std::map<std::string, YAML::Mark> seen;
    for (auto it = node.begin(); it != node.end(); ++it) {
      const YAML::Node& key = it->first;
      if (!key.IsScalar()) fail(key.Mark(), "a key must be a plain name, not a list, map or empty value");
      const std::string raw = key.Scalar(), k = shown(raw);
      if (raw.empty()) fail(key.Mark(), "a key must be a plain name, not empty");
      if (raw.find('.') != std::string::npos) {
        const size_t dot = raw.find('.');
        fail(key.Mark(), "key '" + k + "' contains a '.': write nested keys, e.g. " + shown(raw.substr(0, dot)) + ": {" +
                             shown(raw.substr(dot + 1)) + ": ...} (a dotted path is for --set only)");
      }
      const auto [at, fresh] = seen.emplace(raw, key.Mark());
      if (!fresh)
        fail(key.Mark(), "duplicate key '" + k + "' (first given at line " + std::to_string(at->second.line + 1) + ", column " +
                             std::to_string(at->second.column + 1) + ")");
      check_tree(it->second, depth + 1, count, fail);
    }
  }
}

// Sets the value at `parts` (checked by the caller: every existing node on the way is a map).
void set_path(YAML::Node node, const std::vector<std::string>& parts, size_t i, const YAML::Node& value) {
  if (i + 1 == parts.size()) {
    node[parts[i]] = value;
    return;
  }
  if (!node[parts[i]]) node[parts[i]] = YAML::Node(YAML::NodeType::Map);
  set_path(node[parts[i]], parts, i + 1, value);
}

}  // namespace

bool parse_integer(const std::string& text, long long& value) {
  std::string t = text;
  if (!t.empty() && t[0] == '+') t = t.substr(1);
  const size_t digits = !t.empty() && t[0] == '-' ? 1 : 0;
  if (t.size() <= digits) return false;
  for (size_t i = digits; i < t.size(); ++i)
    if (t[i] < '0' || t[i] > '9') return false;
  if (t[digits] == '0' && t.size() > digits + 1) return false;  // 064, 08: no octal, no leading zero
  const auto r = std::from_chars(t.data(), t.data() + t.size(), value);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

bool parse_number(const YAML::Node& node, double& value) {
  if (!node.IsScalar()) return false;
  double v;
  if (!YAML::convert<double>::decode(node, v) || !std::isfinite(v)) return false;
  value = v;
  return true;
}

std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates) {
  if (word.size() > 100) return "";  // nothing is that long; and the distance is quadratic
  std::string best;
  size_t best_score = std::string::npos;
  for (const auto& c : candidates) {
    size_t score = edit_distance(word, c);
    if (word.find('.') != std::string::npos || c.find('.') != std::string::npos) {
      // The right name in the wrong group (wall.nubar), or a group-less name (nubar).
      if (last_part(word) == last_part(c)) score = std::min<size_t>(score, 1);
    }
    if (score < best_score) best_score = score, best = c;
  }
  if (best.empty() || best == word) return "";
  const size_t allowed = std::max<size_t>(1, std::min<size_t>(3, word.size() / 3));
  return best_score <= allowed ? " (did you mean '" + best + "'?)" : "";
}

KeySpec positive_key(const std::string& path, const std::string& default_text, const std::string& help) {
  KeySpec k{path, KeyType::Number};
  k.min = 0;
  k.min_inclusive = false;
  k.default_text = default_text;
  k.help = help;
  return k;
}

KeySpec integer_key(const std::string& path, const std::string& default_text, int min, int max, const std::string& help) {
  KeySpec k{path, KeyType::Integer};
  k.min = min;
  k.max = max;
  k.default_text = default_text;
  k.help = help;
  return k;
}

std::string KeySpec::rule() const {
  std::ostringstream o;
  const std::string name = path.substr(path.rfind('.') + 1);
  switch (type) {
    case KeyType::String: {
      o << name << " is " << (choice_noun.empty() ? "" : choice_noun + ", ") << "one of";
      for (size_t i = 0; i < choices.size(); ++i) o << (i ? ", " : " ") << choices[i];
      return o.str();
    }
    case KeyType::Bool: return name + " is true or false";
    case KeyType::Table: return name + " is a list of entries";
    default: break;
  }
  const std::string kind = type == KeyType::Integer ? "an integer" : "a number";
  const std::string bounds = describe(name);
  o << (bounds.empty() ? name + " is " + kind : bounds);
  if (list_only) o << ", given as a list";
  return o.str();
}

std::string SceneFile::where(const std::string& path) const {
  // An overridden path, or one inside an overridden subtree, is reported by its --set argument.
  for (const auto& kv : overridden)
    if (path == kv.first || path.rfind(kv.first + ".", 0) == 0 || (!path.empty() && kv.first.rfind(path + ".", 0) == 0))
      return kv.second;
  YAML::Node node;
  node.reset(root);
  YAML::Mark mark = root.Mark();
  for (const auto& part : split_path(path)) {
    const YAML::Node& cnode = node;
    if (!cnode.IsMap() || !cnode[part]) break;
    // An empty value has no position of its own: point at its key.
    for (auto it = cnode.begin(); it != cnode.end(); ++it)
      if (it->first.IsScalar() && it->first.Scalar() == part) mark = it->second.IsNull() ? it->first.Mark() : it->second.Mark();
    node.reset(cnode[part]);
  }
  if (mark.line < 0) return this->path;
  return mark_text(this->path, mark);
}

void SceneFile::fail(const std::string& path, const std::string& message) const {
  throw ConfigError(where(path) + ": error: " + message);
}

void SceneFile::fail_at(const YAML::Node& node, const std::string& message) const {
  throw ConfigError(mark_text(this->path, node.Mark()) + ": error: " + message);
}

std::optional<YAML::Node> SceneFile::find(const std::string& path) const {
  YAML::Node node;
  node.reset(root);
  for (const auto& part : split_path(path)) {
    const YAML::Node& cnode = node;
    if (!cnode.IsMap() || !cnode[part]) return std::nullopt;
    node.reset(cnode[part]);
  }
  return node;
}

// The reads use the validation's parsers; a value they cannot read (a key read without being
// declared, a bug) is a ConfigError at its position, never a yaml-cpp exception.
double SceneFile::number(const std::string& path, double fallback) const {
  auto n = find(path);
  if (!n) return fallback;
  double v;
  if (!parse_number(*n, v)) fail(path, "'" + path + "' is not a number");
  return v;
}
int SceneFile::integer(const std::string& path, int fallback) const {
  auto n = find(path);
  if (!n) return fallback;
  long long v;
  if (!n->IsScalar() || !parse_integer(n->Scalar(), v) || v < INT32_MIN || v > INT32_MAX)
    fail(path, "'" + path + "' is not an integer");
  return static_cast<int>(v);
}
std::string SceneFile::string(const std::string& path, const std::string& fallback) const {
  auto n = find(path);
  if (!n) return fallback;
  if (!n->IsScalar()) fail(path, "'" + path + "' must be a single value");
  return n->Scalar();
}
bool SceneFile::boolean(const std::string& path, bool fallback) const {
  auto n = find(path);
  if (!n) return fallback;
  bool b;
  if (!n->IsScalar() || !YAML::convert<bool>::decode(*n, b)) fail(path, "'" + path + "' is not true or false");
  return b;
}
std::vector<double> SceneFile::numbers(const std::string& path, const std::vector<double>& fallback) const {
  auto n = find(path);
  if (!n) return fallback;
  std::vector<double> out;
  double v;
  if (n->IsSequence()) {
    for (size_t i = 0; i < n->size(); ++i) {
      if (!parse_number((*n)[i], v)) fail(path, "'" + path + "' holds a value that is not a number");
      out.push_back(v);
    }
    return out;
  }
  if (!parse_number(*n, v)) fail(path, "'" + path + "' is not a number");
  return {v};
}

namespace {

// The declared default of `path`, as a one-value YAML document.
YAML::Node declared_default(const SceneFile& f, const std::string& path) {
  for (const auto& k : f.schema)
    if (k.path == path) {
      if (k.default_text.empty()) throw std::logic_error("key '" + path + "' is required: it has no default to read");
      return YAML::Load(k.default_text);
    }
  throw std::logic_error("key '" + path + "' is read but not declared in the scene's schema");
}

[[noreturn]] void bad_default(const std::string& path, const std::string& what) {
  throw std::logic_error("the declared default of '" + path + "' is not " + what);
}

}  // namespace

double SceneFile::number(const std::string& path) const {
  if (find(path)) return number(path, 0);
  double v;
  if (!parse_number(declared_default(*this, path), v)) bad_default(path, "a number");
  return v;
}
int SceneFile::integer(const std::string& path) const {
  if (find(path)) return integer(path, 0);
  long long v;
  const YAML::Node d = declared_default(*this, path);
  if (!d.IsScalar() || !parse_integer(d.Scalar(), v)) bad_default(path, "an integer");
  return static_cast<int>(v);
}
std::string SceneFile::string(const std::string& path) const {
  if (find(path)) return string(path, "");
  const YAML::Node d = declared_default(*this, path);
  if (!d.IsScalar()) bad_default(path, "a single value");
  return d.Scalar();
}
bool SceneFile::boolean(const std::string& path) const {
  if (find(path)) return boolean(path, false);
  bool b;
  const YAML::Node d = declared_default(*this, path);
  if (!d.IsScalar() || !YAML::convert<bool>::decode(d, b)) bad_default(path, "true or false");
  return b;
}
std::vector<double> SceneFile::numbers(const std::string& path) const {
  if (find(path)) return numbers(path, {});
  const YAML::Node d = declared_default(*this, path);
  std::vector<double> out;
  double v;
  if (d.IsScalar() && parse_number(d, v)) return {v};
  if (!d.IsSequence()) bad_default(path, "a number or a list of numbers");
  for (size_t i = 0; i < d.size(); ++i) {
    if (!parse_number(d[i], v)) bad_default(path, "a list of numbers");
    out.push_back(v);
  }
  return out;
}

SceneFile load_scene_file(const std::string& path, const std::vector<std::string>& overrides) {
  SceneFile f;
  f.path = path;
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) throw ConfigError(path + ": error: cannot open the scene file: " + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw ConfigError(path + ": error: is a directory, not a scene file");
  if (!S_ISREG(st.st_mode) && !S_ISFIFO(st.st_mode)) throw ConfigError(path + ": error: is not a regular file");
  std::string text;
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw ConfigError(path + ": error: cannot open the scene file");
    text.resize(kMaxFileBytes + 1);
    in.read(text.data(), kMaxFileBytes + 1);
    if (in.bad()) throw ConfigError(path + ": error: cannot read the scene file");
    text.resize(static_cast<size_t>(in.gcount()));
  }
  if (static_cast<std::streamsize>(text.size()) > kMaxFileBytes)
    throw ConfigError(path + ": error: the scene file is larger than 1 MiB");
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(text);
  } catch (const YAML::DeepRecursion& e) {
    throw ConfigError(mark_text(path, e.mark) + ": error: malformed YAML: nested too deeply");
  } catch (const YAML::Exception& e) {
    throw ConfigError(mark_text(path, e.mark) + ": error: malformed YAML: " + e.msg);
  }
  if (docs.size() > 1)
    throw ConfigError(mark_text(path, docs[1].Mark()) + ": error: a second YAML document ('---'); a scene file holds one");
  if (docs.empty() || !docs[0].IsMap())
    throw ConfigError(mark_text(path, docs.empty() ? YAML::Mark() : docs[0].Mark()) +
                      ": error: a scene file is a YAML mapping of keys to values");
  f.root = docs[0];
  long count = 0;
  check_tree(f.root, 0, count, [&](const YAML::Mark& m, const std::string& msg) {
    throw ConfigError((m.line < 0 ? path : mark_text(path, m)) + ": error: " + msg);
  });
  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    const std::string arg = "--set " + shown(o);  // in messages: one line, cut when long
    if (eq == std::string::npos || eq == 0) throw ConfigError(arg + ": error: expected --set KEY=VALUE");
    const std::string key = o.substr(0, eq);
    auto parts = split_path(key);
    if (key.back() == '.') parts.push_back("");
    for (const auto& part : parts)
      if (part.empty() || part.find_first_of(" \t\n\r") != std::string::npos)
        throw ConfigError(arg + ": error: '" + key + "' is not a key path (names joined by '.', e.g. state.nubar)");
    // Every existing node on the way must be a group of keys.
    YAML::Node node;
    node.reset(f.root);
    std::string prefix;
    for (size_t i = 0; i + 1 < parts.size(); ++i) {
      prefix += (i ? "." : "") + parts[i];
      const YAML::Node& cnode = node;
      if (!cnode[parts[i]]) break;
      const YAML::Node next = cnode[parts[i]];
      if (!next.IsMap())
        throw ConfigError(arg + ": error: '" + prefix + "' is a value, not a group of keys" +
                          (next.IsSequence() ? "; set the whole list, e.g. --set '" + prefix + "=[...]'" : ""));
      node.reset(next);
    }
    std::vector<YAML::Node> values;
    try {
      values = YAML::LoadAll(o.substr(eq + 1));
    } catch (const YAML::Exception& e) {
      throw ConfigError(arg + ": error: malformed value: " + e.msg);
    }
    if (values.size() > 1) throw ConfigError(arg + ": error: the value holds more than one YAML document");
    const YAML::Node value = values.empty() ? YAML::Node() : values[0];
    long n = 0;
    check_tree(value, static_cast<int>(parts.size()), n,
               [&](const YAML::Mark&, const std::string& msg) { throw ConfigError(arg + ": error: " + msg); });
    set_path(f.root, parts, 0, value);
    f.overridden[key] = arg;
  }
  return f;
}

namespace {

void check_scalar(const SceneFile& f, const std::string& path, const YAML::Node& n, const KeySpec& spec) {
  // Reported at the value itself (a list element too), or at the --set argument that gave it.
  auto bad = [&](const std::string& message) {
    if (f.where(path).rfind("--set ", 0) == 0) f.fail(path, message);
    if (n.Mark().line >= 0) f.fail_at(n, message);
    f.fail(path, message);
  };
  if (n.IsNull()) f.fail(path, "'" + path + "' has no value (" + spec.rule() + ")");
  if (!n.IsScalar()) bad("'" + path + "' must be a single value: " + spec.rule());
  const std::string text = shown(n.Scalar());
  switch (spec.type) {
    case KeyType::String: {
      for (const auto& c : spec.choices)
        if (c == n.Scalar()) return;
      if (!spec.choice_noun.empty()) {
        std::string list;
        for (const auto& c : spec.choices) list += (list.empty() ? "" : ", ") + c;
        bad("'" + path + "' = " + text + " is not " + spec.choice_noun + " (one of " + list + ")" +
            did_you_mean(n.Scalar(), spec.choices));
      }
      bad("'" + path + "' = " + text + " breaks the rule: " + spec.rule() + did_you_mean(n.Scalar(), spec.choices));
      return;
    }
    case KeyType::Bool: {
      bool b;
      if (!YAML::convert<bool>::decode(n, b)) bad("'" + path + "' = " + text + " is not true or false");
      return;
    }
    default: break;
  }
  double v = 0;
  if (spec.type == KeyType::Integer) {
    long long i;
    if (!parse_integer(n.Scalar(), i))
      bad("'" + path + "' = " + text + " is not an integer (decimal digits only; " + spec.rule() + ")");
    v = static_cast<double>(i);
  } else if (!parse_number(n, v)) {
    bad("'" + path + "' = " + text + " is not a number (" + spec.rule() + ")");
  }
  if (!spec.contains(v)) bad("'" + path + "' = " + text + " breaks the rule " + spec.rule() + " (" + spec.help + ")");
}

void walk(const SceneFile& f, const YAML::Node& node, const std::string& prefix, const std::vector<KeySpec>& schema) {
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = it->first.Scalar();  // load_scene_file refused every other key
    const std::string path = prefix.empty() ? key : prefix + "." + key;
    const YAML::Node value = it->second;
    const KeySpec* spec = nullptr;
    bool is_group = false;
    for (const auto& s : schema) {
      if (s.path == path) spec = &s;
      if (s.path.rfind(path + ".", 0) == 0) is_group = true;
    }
    if (spec && spec->type == KeyType::Table) {
      if (!value.IsSequence() || value.size() == 0) f.fail(path, "'" + path + "' must be a non-empty list of entries: " + spec->help);
    } else if (spec) {
      if (value.IsSequence()) {
        if (!spec->list_allowed && !spec->list_only) f.fail(path, "'" + path + "' takes one value, not a list: " + spec->rule());
        if (value.size() == 0) f.fail(path, "'" + path + "' is an empty list");
        for (size_t i = 0; i < value.size(); ++i) check_scalar(f, path, value[i], *spec);
      } else {
        if (spec->list_only) f.fail(path, "'" + path + "' must be a list: " + spec->rule());
        check_scalar(f, path, value, *spec);
      }
    } else if (is_group) {
      if (!value.IsMap()) f.fail(path, "'" + path + "' is a group of keys, not a value");
      walk(f, value, path, schema);
    } else {
      // Candidates: every key path, and every group (stat -> state).
      std::vector<std::string> paths;
      for (const auto& s : schema) {
        paths.push_back(s.path);
        for (size_t dot = s.path.find('.'); dot != std::string::npos; dot = s.path.find('.', dot + 1))
          if (std::find(paths.begin(), paths.end(), s.path.substr(0, dot)) == paths.end()) paths.push_back(s.path.substr(0, dot));
      }
      const std::string hint = did_you_mean(path, paths);
      std::string known;
      for (const auto& s : schema)
        if (s.path.rfind(prefix.empty() ? "" : prefix + ".", 0) == 0) known += (known.empty() ? "" : ", ") + s.path;
      f.fail(path, "unknown key '" + shown(path) + "'" + (hint.empty() ? " (known here: " + known + "; see docs/scenes.md)" : hint));
    }
  }
}

}  // namespace

void validate(const SceneFile& file, const std::vector<KeySpec>& schema) {
  walk(file, file.root, "", schema);
  for (const auto& s : schema)
    if (s.default_text.empty() && !file.find(s.path)) file.fail("", "missing required key '" + s.path + "' (" + s.help + ")");
}

}  // namespace nc
