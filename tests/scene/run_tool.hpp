#pragma once
// Runs the neutral_curve executable from the tests with an argument vector (no shell, so any
// argument reaches it byte for byte), capturing stdout and stderr, with a timeout.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace nc::testing {

struct ToolRun {
  pid_t pid = -1;
  bool exited = false;     // ended by exit (status in code)
  int code = -1;
  bool signaled = false;   // ended by a signal (in sig), or killed at the timeout
  int sig = 0;
  bool timed_out = false;
  double seconds = 0;
  std::string out, err;
  std::chrono::steady_clock::time_point start;
  std::string out_path, err_path;
};

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Starts the tool; `env` entries (NAME=VALUE) replace or add to the environment.
inline ToolRun start_tool(const std::vector<std::string>& args, const std::string& cwd = "",
                          const std::vector<std::string>& env = {}) {
  namespace fs = std::filesystem;
  static int serial = 0;
  ToolRun r;
  const fs::path base = fs::temp_directory_path() / "neutral_run_tool";
  fs::create_directories(base);
  const std::string tag = std::to_string(::getpid()) + "_" + std::to_string(serial++);
  r.out_path = (base / (tag + ".out")).string();
  r.err_path = (base / (tag + ".err")).string();
  // NEUTRAL_TOOL runs these tests against another build of the tool (e.g. an older one).
  const char* tool = std::getenv("NEUTRAL_TOOL");
  std::vector<std::string> argv_s = {tool && *tool ? tool : NEUTRAL_BINARY};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_s;
  for (char** e = environ; *e; ++e) {
    const std::string kv = *e;
    bool replaced = false;
    for (const auto& x : env) replaced = replaced || kv.substr(0, kv.find('=') + 1) == x.substr(0, x.find('=') + 1);
    if (!replaced) env_s.push_back(kv);
  }
  for (const auto& x : env) env_s.push_back(x);
  std::vector<char*> envp;
  for (auto& e : env_s) envp.push_back(e.data());
  envp.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  if (!cwd.empty()) posix_spawn_file_actions_addchdir_np(&fa, cwd.c_str());
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, r.out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_addopen(&fa, 2, r.err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  r.start = std::chrono::steady_clock::now();
  if (posix_spawn(&r.pid, argv[0], &fa, nullptr, argv.data(), envp.data()) != 0) r.pid = -1;
  posix_spawn_file_actions_destroy(&fa);
  return r;
}

// Waits for a started run (killing it at `timeout_s`) and collects its outcome.
inline void finish_tool(ToolRun& r, double timeout_s = 300) {
  if (r.pid < 0) return;
  int status = 0;
  while (true) {
    const pid_t w = ::waitpid(r.pid, &status, WNOHANG);
    if (w == r.pid) break;
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - r.start).count();
    if (t > timeout_s && !r.timed_out) {
      r.timed_out = true;
      ::kill(r.pid, SIGKILL);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - r.start).count();
  r.exited = WIFEXITED(status);
  r.code = r.exited ? WEXITSTATUS(status) : -1;
  r.signaled = WIFSIGNALED(status);
  r.sig = r.signaled ? WTERMSIG(status) : 0;
  r.out = read_text(r.out_path);
  r.err = read_text(r.err_path);
  std::filesystem::remove(r.out_path);
  std::filesystem::remove(r.err_path);
}

inline ToolRun run_tool(const std::vector<std::string>& args, const std::string& cwd = "",
                        const std::vector<std::string>& env = {}, double timeout_s = 300) {
  ToolRun r = start_tool(args, cwd, env);
  finish_tool(r, timeout_s);
  return r;
}

// Lines of a text (a last line without '\n' counts).
inline int count_lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n + (!s.empty() && s.back() != '\n');
}

// Files a run may leave only while it runs: its staging directory, gnuplot's partial picture.
inline std::vector<std::string> leftovers(const std::filesystem::path& dir) {
  std::vector<std::string> found;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return found;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(".neutral_curve-run.", 0) == 0 || name.find(".tmp") != std::string::npos ||
        name.find(".part") != std::string::npos || name == ".gnuplot.log")
      found.push_back(e.path().string());
  }
  return found;
}

}  // namespace nc::testing
