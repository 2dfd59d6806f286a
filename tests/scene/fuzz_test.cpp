// Fuzz test of the scene reader and the run around it (issue 11). Every scene file in yaml/ is
// mutated kMutationsPerScene times, deterministically (fixed seeds): values swapped for other
// types, keys deleted, duplicated and misspelled (a '.' put into one too), numbers replaced
// by values at and beyond their ranges and in other notations (064, 1e2, 48.0, .nan, 1e309),
// bytes corrupted, the text truncated, and structures appended (a second document, a flat
// dotted key, a list as key, deep nesting). 60 more runs give figure2.yaml one to three
// hostile --set arguments (paths misspelled, cut, run through values; values of every kind).
// Each mutant is run as
//   neutral_curve MUTANT --check --out DIR
// (validation only: --check reads, validates and counts the cases, computes nothing), and
// the mutants of the base_state scenes that validate are also run for real at
// discretization.N = 16 with their picture, so the staging, commit and plotting paths are
// exercised as well. Asserted for every run: it ends by exit (never a signal or the timeout)
// with status 0, 1 or 2; status 2 comes within 0.75 s with exactly one line on stderr; no
// temporary file or staging directory is left; --check creates nothing; a failed real run
// leaves no output directory behind.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <regex>
#include <string>
#include <vector>

#include "scene/run_tool.hpp"

namespace fs = std::filesystem;
using nc::testing::count_lines;
using nc::testing::finish_tool;
using nc::testing::leftovers;
using nc::testing::start_tool;
using nc::testing::ToolRun;

namespace {

constexpr int kMutationsPerScene = 24;

struct Span {
  size_t begin, end;
};

bool comment_line(const std::string& text, size_t pos) {
  const size_t start = text.rfind('\n', pos == 0 ? 0 : pos - 1);
  const size_t s = start == std::string::npos ? 0 : start + 1;
  const size_t first = text.find_first_not_of(" \t", s);
  return first != std::string::npos && text[first] == '#';
}

// Keys ("name:" followed by a space or end of line), outside comments.
std::vector<Span> keys(const std::string& text) {
  std::vector<Span> out;
  static const std::regex re("[A-Za-z_][A-Za-z0-9_]*:(?=[ \\n])");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator(); ++it) {
    const size_t b = it->position(), e = b + it->length() - 1;  // without the colon
    if (b > 0 && (std::isalnum(static_cast<unsigned char>(text[b - 1])) || text[b - 1] == '_')) continue;
    if (!comment_line(text, b)) out.push_back({b, e});
  }
  return out;
}

// Scalar values: after "key: ", up to ',', '}', ']', '#' or the end of the line.
std::vector<Span> scalars(const std::string& text) {
  std::vector<Span> out;
  for (const auto& k : keys(text)) {
    size_t b = k.end + 1;
    while (b < text.size() && text[b] == ' ') ++b;
    if (b >= text.size() || text[b] == '\n' || text[b] == '[' || text[b] == '{') continue;
    size_t e = b;
    while (e < text.size() && std::string(",}]#\n").find(text[e]) == std::string::npos) ++e;
    while (e > b && text[e - 1] == ' ') --e;
    if (e > b) out.push_back({b, e});
  }
  return out;
}

// Numbers in values (not inside names such as figure6 or e_p), outside comments.
std::vector<Span> numbers(const std::string& text) {
  std::vector<Span> out;
  static const std::regex re("-?[0-9]+(\\.[0-9]+)?([eE][-+]?[0-9]+)?");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator(); ++it) {
    const size_t b = it->position(), e = b + it->length();
    if (b > 0 && (std::isalpha(static_cast<unsigned char>(text[b - 1])) || text[b - 1] == '_' || text[b - 1] == '.')) continue;
    if (!comment_line(text, b)) out.push_back({b, e});
  }
  return out;
}

template <class T>
const T& pick(const std::vector<T>& v, std::mt19937& rng) {
  return v[std::uniform_int_distribution<size_t>(0, v.size() - 1)(rng)];
}

std::string mutate_once(std::string t, std::mt19937& rng, std::string& what) {
  auto uni = [&](size_t n) { return std::uniform_int_distribution<size_t>(0, n - 1)(rng); };
  const int op = static_cast<int>(uni(8));
  const auto ks = keys(t);
  const auto ss = scalars(t);
  const auto ns = numbers(t);
  switch (op) {
    case 0: {  // a value of another type
      if (ss.empty()) break;
      static const std::vector<std::string> others = {"[1, 2]", "{a: 1}", "\"text\"", "true", "~", "[]", "{}", "yes",
                                                      "-1", "[[0.5]]", "!!str 5", "&a 1", "*nope", "''", "chebyshev"};
      const Span s = pick(ss, rng);
      const std::string v = pick(others, rng);
      what += "value '" + t.substr(s.begin, s.end - s.begin) + "' -> " + v + "; ";
      return t.replace(s.begin, s.end - s.begin, v);
    }
    case 1: {  // a key deleted: its line, or its "key: value" in a flow map
      if (ks.empty()) break;
      const Span k = pick(ks, rng);
      if (uni(2) == 0) {
        const size_t b = t.rfind('\n', k.begin) == std::string::npos ? 0 : t.rfind('\n', k.begin) + 1;
        const size_t e = t.find('\n', k.begin) == std::string::npos ? t.size() : t.find('\n', k.begin) + 1;
        what += "line deleted: " + t.substr(b, e - b - (e > b && t[e - 1] == '\n')) + "; ";
        return t.erase(b, e - b);
      }
      size_t e = k.end + 1;
      int depth = 0;
      while (e < t.size() && !(depth == 0 && (t[e] == ',' || t[e] == '}' || t[e] == '\n'))) {
        depth += t[e] == '[' || t[e] == '{';
        depth -= t[e] == ']' || t[e] == '}';
        ++e;
      }
      if (e < t.size() && t[e] == ',') ++e;
      what += "key deleted: " + t.substr(k.begin, e - k.begin) + "; ";
      return t.erase(k.begin, e - k.begin);
    }
    case 2: {  // a line or a "key: scalar" duplicated
      if (ks.empty()) break;
      const Span k = pick(ks, rng);
      if (uni(2) == 0) {
        const size_t b = t.rfind('\n', k.begin) == std::string::npos ? 0 : t.rfind('\n', k.begin) + 1;
        const size_t e = t.find('\n', k.begin) == std::string::npos ? t.size() : t.find('\n', k.begin) + 1;
        std::string line = t.substr(b, e - b);
        if (line.empty() || line.back() != '\n') line += '\n';
        what += "line duplicated; ";
        return t.insert(e, line);
      }
      for (const auto& s : ss)
        if (s.begin > k.end && s.begin <= k.end + 3) {
          const std::string pair = t.substr(k.begin, s.end - k.begin);
          what += "pair duplicated: " + pair + "; ";
          return t.insert(k.begin, pair + (t.find('{') < k.begin ? ", " : "\n"));
        }
      break;
    }
    case 3: {  // a key misspelled
      if (ks.empty()) break;
      const Span k = pick(ks, rng);
      const size_t at = k.begin + uni(k.end - k.begin);
      static const std::string letters = "abcdefghijklmnopqrstuvwxyz_.";
      const char c = letters[uni(letters.size())];
      const std::string before = t.substr(k.begin, k.end - k.begin);
      switch (uni(4)) {
        case 0: t[at] = c; break;
        case 1: t.insert(at, 1, c); break;
        case 2: if (k.end - k.begin > 1) t.erase(at, 1); break;
        default: t[at] = static_cast<char>(std::toupper(static_cast<unsigned char>(t[at]))); break;
      }
      what += "key " + before + " misspelled; ";
      return t;
    }
    case 4: {  // a number at or beyond a range, or in another notation
      if (ns.empty()) break;
      static const std::vector<std::string> values = {
          "0", "-0", "-1", "1", "1.0000001", "0.65", "0.6499999", "2000", "2001", "2002", "8", "6", "7", "1e308",
          "1e309", "-1e308", "4.9e-324", ".nan", ".inf", "-.inf", "064", "08", "0x10", "1e2", "48.0", "99999999999999999999",
          "1_000", "2147483648", "-2147483649", "0.0", "1e-300", "1000000001", "+5", "5."};
      const Span s = pick(ns, rng);
      const std::string v = pick(values, rng);
      what += "number " + t.substr(s.begin, s.end - s.begin) + " -> " + v + "; ";
      return t.replace(s.begin, s.end - s.begin, v);
    }
    case 5: {  // bytes corrupted
      static const std::string special = std::string("\0\xff:[]{}\"'\t\n&*!%@`|>-?,#", 24);
      const size_t n = 1 + uni(3);
      for (size_t i = 0; i < n && !t.empty(); ++i) {
        const size_t at = uni(t.size());
        t[at] = uni(2) ? special[uni(special.size())] : static_cast<char>(uni(256));
      }
      what += std::to_string(n) + " bytes corrupted; ";
      return t;
    }
    case 6: {  // truncated
      const size_t at = uni(t.size() + 1);
      what += "truncated at " + std::to_string(at) + "; ";
      return t.substr(0, at);
    }
    default: {  // a structure appended
      static const std::vector<std::string> tails = {
          "\n---\nscene: base_state\n", "\nstate.nubar: 0.4\n", "\n? [a, b]\n: 1\n",
          "\nx: " + std::string(40, '[') + std::string(40, ']') + "\n", "\nlimits: {max_cases: 1}\n",
          "\nscene: base_state\n", "\n&anchor a: *anchor\n", "\n\"\": 1\n", "\nstate: {nubar: 0.2}\n",
          "\n!!binary AAAA: 1\n"};
      const std::string tail = pick(tails, rng);
      what += "appended " + tail.substr(1, 20) + "; ";
      return t + tail;
    }
  }
  what += "unchanged; ";
  return t;
}

std::string shown(const std::string& s) {
  std::string o;
  for (unsigned char c : s) o += c < 0x20 || c >= 0x7f ? '?' : static_cast<char>(c);
  return o;
}

struct Job {
  std::string label, what;
  std::vector<std::string> args;
  fs::path out;
  bool check = true;
  ToolRun run;
};

void check_outcome(const Job& j) {
  const ToolRun& r = j.run;
  const std::string ctx = j.label + " [" + shown(j.what) + "] stderr: " + shown(r.err);
  ASSERT_FALSE(r.timed_out) << ctx;
  ASSERT_TRUE(r.exited) << "ended by signal " << r.sig << ": " << ctx;
  EXPECT_TRUE(r.code == 0 || r.code == 1 || r.code == 2) << r.code << ": " << ctx;
  if (r.code == 2) {
    EXPECT_EQ(count_lines(r.err), 1) << ctx;
    EXPECT_LT(r.seconds, 0.75) << ctx;
  }
  EXPECT_TRUE(leftovers(j.out).empty()) << ctx;
  if (j.check) EXPECT_FALSE(fs::exists(j.out)) << "--check created " << j.out << ": " << ctx;
  if (!j.check && r.code != 0) EXPECT_FALSE(fs::exists(j.out)) << "a failed run left " << j.out << ": " << ctx;
  if (!j.check && r.code == 0) EXPECT_TRUE(fs::exists(j.out / ".neutral_curve.manifest")) << ctx;
}

// Runs the jobs two at a time (the machine's two cores).
void run_all(std::vector<Job>& jobs) {
  size_t next = 0;
  std::vector<Job*> running;
  while (next < jobs.size() || !running.empty()) {
    while (running.size() < 2 && next < jobs.size()) {
      Job& j = jobs[next++];
      j.run = start_tool(j.args);
      running.push_back(&j);
    }
    Job* j = running.front();
    running.erase(running.begin());
    finish_tool(j->run, 60);
    check_outcome(*j);
  }
}

}  // namespace

TEST(Fuzz, MutatedScenesEndCleanly) {
  const auto t0 = std::chrono::steady_clock::now();
  const fs::path work = fs::temp_directory_path() / "neutral_fuzz";
  fs::remove_all(work);
  fs::create_directories(work);
  std::vector<fs::path> scenes;
  for (const auto& e : fs::directory_iterator(fs::path(NEUTRAL_SOURCE_DIR) / "yaml"))
    if (e.path().extension() == ".yaml") scenes.push_back(e.path());
  std::sort(scenes.begin(), scenes.end());
  ASSERT_GE(scenes.size(), 8u);

  std::vector<Job> checks;
  for (size_t f = 0; f < scenes.size(); ++f) {
    std::ifstream in(scenes[f], std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (int m = 0; m < kMutationsPerScene; ++m) {
      std::mt19937 rng(static_cast<unsigned>(1000 * f + m));
      Job j;
      std::string mutant = mutate_once(text, rng, j.what);
      if (rng() % 3 == 0) mutant = mutate_once(mutant, rng, j.what);
      const std::string name = scenes[f].stem().string() + "_" + std::to_string(m);
      const fs::path file = work / (name + ".yaml");
      std::ofstream(file, std::ios::binary) << mutant;
      j.label = name;
      j.out = work / ("out_" + name);
      j.args = {file.string(), "--check", "--out", j.out.string()};
      checks.push_back(j);
    }
  }
  run_all(checks);

  // Hostile overrides of one scene: a key path from the schema, misspelled, extended or cut,
  // with a value of any kind.
  {
    static const std::vector<std::string> paths = {
        "state.nubar", "state.width", "wall.e_w", "material.e_p", "discretization.N", "discretization.method",
        "output.plot", "limits.max_cases", "scene", "problem", "state", "wall.e_w.0", "scene.x", ".", "..", "a..b",
        "state.", ".state", "state.nubar.x", "discretization.N.N", "state.nubr", "stat.nubar", "x", "panels.0.K"};
    static const std::vector<std::string> values = {
        "", "0.2", "[0.1, 0.2]", "{nubar: 0.2}", "{nubar: 0.1, nubar: 0.2}", "064", "1e2", "48.0", "16", "-16", "true",
        "chebyshev", "fd", "base_state", "dispersion", "[", "{", "'", "\"", "a: b: c", "--- a\n--- b", "? [a]\n: 1",
        "*x", "&x [1, *x]", "[[[[[[[[[[[[[[[[[[[[1]]]]]]]]]]]]]]]]]]]", ".nan", "1e309", "~", std::string(300, '9')};
    std::mt19937 rng(4242);
    const std::string fig2 = (fs::path(NEUTRAL_SOURCE_DIR) / "yaml" / "figure2.yaml").string();
    std::vector<Job> sets;
    for (int m = 0; m < 60; ++m) {
      Job j;
      j.label = "set_" + std::to_string(m);
      j.out = work / ("out_" + j.label);
      j.args = {fig2, "--check", "--out", j.out.string()};
      const int n = 1 + static_cast<int>(rng() % 3);
      for (int k = 0; k < n; ++k) {
        const std::string arg = pick(paths, rng) + "=" + pick(values, rng);
        j.args.push_back("--set");
        j.args.push_back(arg);
        j.what += "--set " + arg + " ";
      }
      sets.push_back(j);
    }
    run_all(sets);
    checks.insert(checks.end(), sets.begin(), sets.end());
  }

  // The base_state mutants that validate, run for real.
  std::vector<Job> runs;
  int accepted = 0, refused = 0;
  for (const auto& c : checks) {
    if (c.run.code == 0) ++accepted;
    if (c.run.code == 2) ++refused;
    if (c.run.code != 0 || c.run.out.find("scene base_state,") == std::string::npos || c.label.rfind("set_", 0) == 0) continue;
    Job j = c;
    j.check = false;
    j.label += " (run)";
    j.args = {c.args[0], "--out", c.out.string(), "--set", "discretization.N=16"};
    runs.push_back(j);
  }
  run_all(runs);
  int ran_ok = 0;
  for (const auto& r : runs) {
    ran_ok += r.run.code == 0;
    if (r.run.code != 0) std::cout << "  " << r.label << " [" << shown(r.what) << "] exit " << r.run.code << ": " << shown(r.run.err) << "\n";
  }

  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "fuzz: " << checks.size() << " mutations (" << kMutationsPerScene << " of each of " << scenes.size()
            << " scenes, 60 of figure2's --set arguments) checked (" << accepted
            << " valid, " << refused << " refused with exit 2), " << runs.size() << " valid base_state mutants run ("
            << ran_ok << " exit 0), " << seconds << " s\n";
  RecordProperty("mutations", static_cast<int>(checks.size()));
  RecordProperty("runs", static_cast<int>(runs.size()));
  EXPECT_GE(checks.size(), 300u);
  EXPECT_GT(refused, 0);
  EXPECT_GT(accepted, 0);
  EXPECT_LT(seconds, 60.0);
  if (!HasFailure()) fs::remove_all(work);
}
