#include "neutral/scene/config.hpp"

#include <cmath>
#include <fstream>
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

std::string fmt(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

std::string mark_text(const std::string& file, const YAML::Mark& m) {
  return file + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

void set_path(YAML::Node node, const std::vector<std::string>& parts, size_t i, const YAML::Node& value) {
  if (i + 1 == parts.size()) {
    node[parts[i]] = value;
    return;
  }
  if (!node[parts[i]] || !node[parts[i]].IsMap()) node[parts[i]] = YAML::Node(YAML::NodeType::Map);
  set_path(node[parts[i]], parts, i + 1, value);
}

}  // namespace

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
      o << name << " is one of";
      for (size_t i = 0; i < choices.size(); ++i) o << (i ? ", " : " ") << choices[i];
      return o.str();
    }
    case KeyType::Bool: return name + " is true or false";
    case KeyType::Table: return name + " is a list of entries";
    default: break;
  }
  const std::string kind = type == KeyType::Integer ? "an integer" : "a number";
  const bool lo = std::isfinite(min), hi = std::isfinite(max);
  if (lo && hi)
    o << fmt(min) << (min_inclusive ? " <= " : " < ") << name << (max_inclusive ? " <= " : " < ") << fmt(max);
  else if (lo)
    o << name << (min_inclusive ? " >= " : " > ") << fmt(min);
  else if (hi)
    o << name << (max_inclusive ? " <= " : " < ") << fmt(max);
  else
    o << name << " is " << kind;
  if (list_only) o << ", given as a list";
  return o.str();
}

std::string SceneFile::where(const std::string& path) const {
  // An overridden path, or one inside an overridden subtree, is reported by its --set argument.
  for (const auto& kv : overridden)
    if (path == kv.first || path.rfind(kv.first + ".", 0) == 0) return kv.second;
  YAML::Node node;
  node.reset(root);
  YAML::Mark mark = root.Mark();
  for (const auto& part : split_path(path)) {
    const YAML::Node& cnode = node;
    if (!cnode.IsMap() || !cnode[part]) break;
    // An empty value has no position of its own: point at its key.
    for (auto it = cnode.begin(); it != cnode.end(); ++it)
      if (it->first.as<std::string>() == part) mark = it->second.IsNull() ? it->first.Mark() : it->second.Mark();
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

double SceneFile::number(const std::string& path, double fallback) const {
  auto n = find(path);
  return n ? n->as<double>() : fallback;
}
int SceneFile::integer(const std::string& path, int fallback) const {
  auto n = find(path);
  return n ? n->as<int>() : fallback;
}
std::string SceneFile::string(const std::string& path, const std::string& fallback) const {
  auto n = find(path);
  return n ? n->as<std::string>() : fallback;
}
bool SceneFile::boolean(const std::string& path, bool fallback) const {
  auto n = find(path);
  return n ? n->as<bool>() : fallback;
}
std::vector<double> SceneFile::numbers(const std::string& path, const std::vector<double>& fallback) const {
  auto n = find(path);
  if (!n) return fallback;
  if (n->IsSequence()) return n->as<std::vector<double>>();
  return {n->as<double>()};
}

SceneFile load_scene_file(const std::string& path, const std::vector<std::string>& overrides) {
  SceneFile f;
  f.path = path;
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": error: cannot open the scene file");
  try {
    f.root = YAML::Load(in);
  } catch (const YAML::Exception& e) {
    throw ConfigError(mark_text(path, e.mark) + ": error: malformed YAML: " + e.msg);
  }
  if (!f.root.IsMap()) throw ConfigError(path + ":1:1: error: a scene file is a YAML mapping of keys to values");
  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    const std::string arg = "--set " + o;
    if (eq == std::string::npos || eq == 0) throw ConfigError(arg + ": error: expected --set KEY=VALUE");
    const std::string key = o.substr(0, eq);
    YAML::Node value;
    try {
      value = YAML::Load(o.substr(eq + 1));
    } catch (const YAML::Exception& e) {
      throw ConfigError(arg + ": error: malformed value: " + e.msg);
    }
    set_path(f.root, split_path(key), 0, value);
    f.overridden[key] = arg;
  }
  return f;
}

namespace {

void check_scalar(const SceneFile& f, const std::string& path, const YAML::Node& n, const KeySpec& spec) {
  if (n.IsNull()) f.fail(path, "'" + path + "' has no value (" + spec.rule() + ")");
  if (!n.IsScalar()) f.fail(path, "'" + path + "' must be a single value: " + spec.rule());
  switch (spec.type) {
    case KeyType::String: {
      const auto s = n.as<std::string>();
      for (const auto& c : spec.choices)
        if (c == s) return;
      f.fail(path, "'" + path + "' = " + s + " breaks the rule: " + spec.rule());
    }
    case KeyType::Bool: {
      bool b;
      if (!YAML::convert<bool>::decode(n, b)) f.fail(path, "'" + path + "' = " + n.Scalar() + " is not true or false");
      return;
    }
    default: break;
  }
  double v;
  if (!YAML::convert<double>::decode(n, v) || !std::isfinite(v))
    f.fail(path, "'" + path + "' = " + n.Scalar() + " is not a number (" + spec.rule() + ")");
  if (spec.type == KeyType::Integer && v != std::floor(v))
    f.fail(path, "'" + path + "' = " + n.Scalar() + " is not an integer (" + spec.rule() + ")");
  const bool low = spec.min_inclusive ? v < spec.min : v <= spec.min;
  const bool high = spec.max_inclusive ? v > spec.max : v >= spec.max;
  if (low || high) f.fail(path, "'" + path + "' = " + n.Scalar() + " breaks the rule " + spec.rule() + " (" + spec.help + ")");
}

void walk(const SceneFile& f, const YAML::Node& node, const std::string& prefix, const std::vector<KeySpec>& schema) {
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = it->first.as<std::string>();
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
      std::string known;
      for (const auto& s : schema)
        if (s.path.rfind(prefix.empty() ? "" : prefix + ".", 0) == 0) known += (known.empty() ? "" : ", ") + s.path;
      f.fail(path, "unknown key '" + path + "' (known here: " + known + "; see docs/scenes.md)");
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
