// neutral_curve SCENE.yaml [--out DIR] [--set KEY=VALUE ...] [--threads N] [--check] [--verbose]
// Under mpirun every rank runs this; rank 0 alone prints and writes (parallel_cases.hpp).
// Exit status: 0 success, 1 a solve or continuation failed, 2 bad input (scene or --out),
// 128 + signal when stopped by SIGTERM, SIGINT or SIGHUP (a neutral curve keeps its traced
// part in both cases).
#include <filesystem>
#include <iostream>
#include <streambuf>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "neutral/base/base_state.hpp"
#include "neutral/core/memory.hpp"
#include "neutral/core/parallel_cases.hpp"
#include "neutral/scene/scene.hpp"

namespace {

// A message as one line: every run of whitespace (newlines included) one space.
std::string one_line(const std::string& s) {
  std::string out;
  for (char c : s) {
    const bool space = c == ' ' || c == '\n' || c == '\r' || c == '\t';
    if (space) {
      if (!out.empty() && out.back() != ' ') out += ' ';
    } else {
      out += c;
    }
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

// Swallows what is written to it, keeping nothing: safe to share between the threads of
// parallel cases (an ostringstream is not).
struct NullBuf : std::streambuf {
  int overflow(int c) override { return traits_type::not_eof(c); }
  std::streamsize xsputn(const char*, std::streamsize n) override { return n; }
};

// MPI ends with main, whichever return it takes.
struct CaseRanks {
  CaseRanks(int* argc, char*** argv) { nc::init_case_ranks(argc, argv); }
  ~CaseRanks() { nc::finalize_case_ranks(); }
};

}  // namespace

int main(int argc, char** argv) {
  nc::keep_freed_memory();
  // First, before any thread exists: signals go to the watcher thread (see output.hpp), and
  // MPI's own threads, started next, inherit the blocked set.
  nc::install_signal_handlers();
  const CaseRanks ranks(&argc, &argv);
  const bool root = nc::case_rank() == 0;
  static NullBuf null_buf;
  // Progress, messages and files from rank 0 only: the other ranks compute cases.
  if (!root) std::cout.rdbuf(&null_buf);
  // Our own messages go through `err`; std::cerr is where LOCA and NOX print their warnings
  // ("Step size reached minimum step size bound"), silenced during a run unless --verbose.
  std::ostream err(root ? std::cerr.rdbuf() : &null_buf);
  std::string scene_path, out_dir;
  std::vector<std::string> sets;
  bool show_schema = false, check_only = false, verbose = false;
  int threads = 0;
  std::string keys_problem = "granular_channel";
  std::string kinds;
  for (const auto& k : nc::scene_kinds()) kinds += "  " + k.name + ": " + k.summary + "\n";
  CLI::App app{"neutral_curve: continuation and stability of channel flows (Wang, Jackson & Sundaresan 1997)"};
  app.footer("Scene kinds (the `scene:` key):\n" + kinds +
             "\nEvery key, its default, range and meaning: docs/scenes.md, or neutral_curve --keys.\n"
             "Examples: yaml/*.yaml. Exit status: 0 done, 1 a solver failed, 2 bad input, 128 + signal if stopped.");
  app.add_option("scene", scene_path, "scene file (YAML)");
  app.add_option("--out", out_dir, "output directory (default out/<scene file stem>/)");
  app.add_option("--set", sets, "replace the value at a dotted key path, e.g. --set wall.e_w=0.97")->take_all();
  app.add_flag("--keys", show_schema, "print every scene key with its default, range and help, and exit");
  app.add_option("--problem", keys_problem, "with --keys: the registered problem whose keys to print (default granular_channel)");
  app.add_option("--threads", threads,
                 "threads computing independent cases (a family's curves, a map's points) and a trace's audit "
                 "(its two symmetry classes), default: the machine's cores, 1 per rank under mpirun; results do "
                 "not depend on it")
      ->check(CLI::Range(1, 4096));
  app.add_flag("--check", check_only, "check the scene, the overrides and --out, print the number of cases, compute nothing");
  app.add_flag("--verbose", verbose, "let LOCA's and NOX's own warnings through to stderr");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    err << "error: " << one_line(e.what()) << " (neutral_curve --help)\n";
    return 2;
  }
  if (show_schema) {
    try {
      std::cout << nc::describe_schema(keys_problem);
    } catch (const std::exception& e) {
      err << one_line(e.what()) << "\n";
      return 2;
    }
    return 0;
  }
  if (scene_path.empty()) {
    err << "error: no scene file given (neutral_curve --help)\n";
    return 2;
  }
  const int cores = static_cast<int>(std::thread::hardware_concurrency());
  nc::set_case_threads(threads > 0 ? threads : nc::case_ranks() > 1 ? 1 : std::max(1, cores));
  nc::SceneInput input;
  try {
    input = nc::read_scene(scene_path, sets);
  } catch (const std::exception& e) {  // ConfigError; anything else is bad input too
    err << one_line(e.what()) << "\n";
    return 2;
  }
  const bool default_out = out_dir.empty();
  if (default_out) out_dir = "out/" + std::filesystem::path(scene_path).stem().string();
  const std::string out_label = "--out " + out_dir + (default_out ? " (the default)" : "");
  if (check_only) {
    try {
      nc::check_output_path(out_dir, out_label);
    } catch (const nc::OutputError& e) {
      err << one_line(e.what()) << "\n";
      return 2;
    }
    std::cout << scene_path << ": ok: scene " << input.kind << ", " << input.cases.size() << " case"
              << (input.cases.size() == 1 ? "" : "s") << "\n";
    return 0;
  }
  // The output directory is checked (and the run's staging directory made in it) before any
  // computation, by rank 0 alone; every rank learns whether it could be.
  nc::OutputDir out(out_dir, out_label);
  int opened = 0;
  if (root) try {
      out.open();
    } catch (const std::exception& e) {
      err << one_line(e.what()) << "\n";
      opened = 2;
    }
  if (nc::share_from_root(opened) != 0) return 2;
  const nc::SceneKind* kind = nc::find_scene_kind(input.kind);
  if (!root && !kind->spreads_cases) return 0;  // nothing here for a second rank
  std::streambuf* const stderr_buf = std::cerr.rdbuf();
  if (!verbose || !root) std::cerr.rdbuf(&null_buf);
  if (!root) {
    // A rank other than 0 runs the scene up to its cases, serves them, and is done.
    try {
      kind->run(input, out, std::cout);
    } catch (const nc::CasesServed&) {
      return 0;
    } catch (const std::exception& e) {
      // Before its first case (a case's failure goes to rank 0 with its result): rank 0 must
      // not wait for this rank, and says why the run failed.
      nc::report_rank_failure(one_line(e.what()));
      return 1;
    }
    nc::report_rank_failure("its scene ended without a case to compute");  // rank 0's did too
    return 0;
  }
  // Every other rank runs this scene too and waits for a case: it must hear from rank 0.
  auto release = [kind] {
    if (kind->spreads_cases) nc::release_case_ranks();
  };
  try {
    const int status = kind->run(input, out, std::cout);
    release();  // a scene whose run ended without handing out its cases
    out.commit();
    std::cerr.rdbuf(stderr_buf);
    std::cout << "wrote";
    for (const auto& f : out.written())
      if (f.size() < 3 || f.substr(f.size() - 3) != ".gp") std::cout << " " << f;
    std::cout << "\n";
    return status;
  } catch (const std::exception& e) {  // SolveError, a failed plot, a file that cannot be written
    out.discard();
    std::cerr.rdbuf(stderr_buf);
    err << scene_path << ": failed: " << one_line(e.what())
        << (out.committed()   ? ""
            : out.published() ? " (the partial results are in " + out_dir + ": summary.json says where it stopped)"
                              : " (nothing written to " + out_dir + ")")
        << "\n";
    release();  // failed before its cases
    return 1;
  }
}
