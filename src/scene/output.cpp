#include "neutral/scene/output.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

extern char** environ;

namespace nc {
namespace fs = std::filesystem;

std::string num(double v) {
  if (!std::isfinite(v)) throw std::runtime_error("refusing to write a non-finite number to a result file");
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

namespace {

// What the signal watcher must clean up: the staging directory of the open run, the
// directories that run created, and a running gnuplot. Every change to the staging directory
// happens under `mutex`, so the watcher, which takes it before cleaning up and never gives it
// back, cannot race a write.
struct Live {
  std::mutex mutex;
  std::string staging;
  std::vector<std::string> created;
  pid_t child = 0;
  // Partial results (OutputDir::publish): where, what is there, and what a signal leaves.
  std::string dir;
  std::vector<std::string> published;
  OutputDir::SignalFiles signal_files;
};
Live& live() {
  static Live* l = new Live;  // never destroyed: the watcher may use it during exit
  return *l;
}

bool plain_name(const std::string& name) {
  return !name.empty() && name != "." && name != ".." && name.find('/') == std::string::npos &&
         name.find('\0') == std::string::npos;
}

std::string errno_text(int e) { return std::strerror(e); }

void remove_staging(const std::string& staging, const std::vector<std::string>& created) {
  std::error_code ec;
  if (!staging.empty()) fs::remove_all(staging, ec);
  for (auto it = created.rbegin(); it != created.rend(); ++it) ::rmdir(it->c_str());  // only if empty
}

std::string one_line(std::string s, size_t max = 400) {
  for (char& c : s)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  std::string out;
  for (char c : s)
    if (!(c == ' ' && (out.empty() || out.back() == ' '))) out += c;
  while (!out.empty() && out.back() == ' ') out.pop_back();
  if (out.size() > max) out = out.substr(0, max) + " ...";
  return out;
}

std::vector<std::string> read_manifest(const std::string& dir) {
  std::vector<std::string> names;
  std::ifstream in(fs::path(dir) / OutputDir::kManifest);
  std::string line;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') names.push_back(line);
  return names;
}

std::string manifest_text(const std::vector<std::string>& names) {
  std::string m = "# the files of the last neutral_curve run into this directory; the next run replaces them as a set\n";
  for (const auto& name : names) m += name + "\n";
  return m;
}

// DIR/name replaced by one rename of DIR/.name.part (the caller holds live().mutex).
void put_file(const std::string& dir, const std::string& name, const std::string& content) {
  const fs::path part = fs::path(dir) / ("." + name + ".part");
  std::error_code ec;
  {
    std::ofstream out(part, std::ios::binary | std::ios::trunc);
    out << content;
    out.flush();
    if (!out) {
      fs::remove(part, ec);
      throw std::runtime_error("cannot write " + (fs::path(dir) / name).string());
    }
  }
  fs::rename(part, fs::path(dir) / name, ec);
  if (ec) {
    const std::string why = ec.message();
    fs::remove(part, ec);
    throw std::runtime_error("cannot write " + (fs::path(dir) / name).string() + ": " + why);
  }
}

// Publishes name (live().mutex held): the first file of a run removes the previous run's.
void publish_locked(Live& l, const std::string& name, const std::string& content) {
  if (l.published.empty())
    for (const auto& old : read_manifest(l.dir))
      if (plain_name(old) && old != name && old.rfind(".neutral_curve", 0) != 0) ::unlink((fs::path(l.dir) / old).c_str());
  put_file(l.dir, name, content);
  if (std::find(l.published.begin(), l.published.end(), name) == l.published.end()) {
    l.published.push_back(name);
    put_file(l.dir, OutputDir::kManifest, manifest_text(l.published));
  }
}

}  // namespace

OutputDir::OutputDir(std::string dir, std::string label) : dir_(std::move(dir)), label_(std::move(label)) {
  if (label_.empty()) label_ = "--out " + dir_;
}

OutputDir::~OutputDir() {
  if (!committed_) discard();
}

void check_output_path(const std::string& dir, const std::string& label) {
  if (dir.empty()) throw OutputError(label + ": error: the output directory is an empty path");
  std::error_code ec;
  fs::path p = fs::absolute(dir, ec);
  if (ec) throw OutputError(label + ": error: " + ec.message());
  // The directory itself, or its nearest existing ancestor, must be a writable directory.
  while (true) {
    struct stat st;
    if (::stat(p.c_str(), &st) == 0) {
      if (!S_ISDIR(st.st_mode))
        throw OutputError(label + ": error: " + (p == fs::absolute(dir) ? "exists and is not a directory" : p.string() + " is not a directory"));
      if (::access(p.c_str(), W_OK | X_OK) != 0)
        throw OutputError(label + ": error: " + p.string() + " is not writable (" + errno_text(errno) + ")");
      return;
    }
    if (errno != ENOENT) throw OutputError(label + ": error: " + p.string() + ": " + errno_text(errno));
    if (!p.has_parent_path() || p.parent_path() == p) throw OutputError(label + ": error: no existing parent directory");
    p = p.parent_path();
  }
}

void OutputDir::open() {
  if (!staging_.empty()) return;
  if (dir_.empty()) throw OutputError(label_ + ": error: the output directory is an empty path");
  // Create the missing components one by one, remembering them (discard removes them again
  // when they are still empty).
  std::vector<fs::path> missing;
  for (fs::path p = fs::path(dir_).lexically_normal(); !p.empty(); p = p.parent_path()) {
    struct stat st;
    if (::lstat(p.c_str(), &st) == 0 || errno != ENOENT) break;
    missing.push_back(p);
    if (p.parent_path() == p) break;
  }
  std::vector<std::string> created;
  for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
    if (::mkdir(it->c_str(), 0777) != 0 && errno != EEXIST) {
      const int e = errno;
      remove_staging("", created);
      throw OutputError(label_ + ": error: cannot create the output directory " + it->string() + ": " + errno_text(e));
    }
    created.push_back(it->string());
  }
  struct stat st;
  if (::stat(dir_.c_str(), &st) != 0) {
    const int e = errno;
    remove_staging("", created);
    throw OutputError(label_ + ": error: cannot use the output directory: " + errno_text(e));
  }
  if (!S_ISDIR(st.st_mode)) throw OutputError(label_ + ": error: exists and is not a directory");
  std::string templ = (fs::path(dir_) / (std::string(kStagingPrefix) + "XXXXXX")).string();
  std::vector<char> buf(templ.begin(), templ.end());
  buf.push_back('\0');
  std::lock_guard<std::mutex> lock(live().mutex);
  if (!::mkdtemp(buf.data())) {
    const int e = errno;
    remove_staging("", created);
    throw OutputError(label_ + ": error: cannot write in the output directory: " + errno_text(e));
  }
  staging_ = buf.data();
  created_ = created;
  live().staging = staging_;
  live().created = created_;
}

void OutputDir::write(const std::string& name, const std::string& content) const {
  if (staging_.empty()) throw std::logic_error("OutputDir::write before open()");
  if (!plain_name(name)) throw std::logic_error("OutputDir::write: not a plain file name: " + name);
  std::lock_guard<std::mutex> lock(live().mutex);
  const fs::path target = fs::path(staging_) / name;
  {
    std::ofstream out(target, std::ios::binary | std::ios::trunc);
    out << content;
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + (fs::path(dir_) / name).string());
  }
  if (std::find(names_.begin(), names_.end(), name) == names_.end()) names_.push_back(name);
}

namespace {
void check_finite(const nlohmann::json& j, const std::string& where) {
  if (j.is_number_float() && !std::isfinite(j.get<double>()))
    throw std::runtime_error("refusing to write a non-finite number to a result file (" + where + ")");
  if (j.is_object())
    for (auto it = j.begin(); it != j.end(); ++it) check_finite(*it, where.empty() ? it.key() : where + "." + it.key());
  if (j.is_array())
    for (size_t i = 0; i < j.size(); ++i) check_finite(j[i], where + "[" + std::to_string(i) + "]");
}
}  // namespace

void OutputDir::write_json(const std::string& name, const nlohmann::json& j) const {
  check_finite(j, name);
  write(name, j.dump(2) + "\n");
}

void OutputDir::publish(const std::string& name, const std::string& content) const {
  if (staging_.empty()) throw std::logic_error("OutputDir::publish before open()");
  if (!plain_name(name)) throw std::logic_error("OutputDir::publish: not a plain file name: " + name);
  std::lock_guard<std::mutex> lock(live().mutex);
  const int dfd = ::open(dir_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0) throw std::runtime_error("cannot open " + dir_ + ": " + errno_text(errno));
  while (::flock(dfd, LOCK_EX) != 0 && errno == EINTR) {
  }
  live().dir = dir_;
  try {
    publish_locked(live(), name, content);
  } catch (...) {
    ::flock(dfd, LOCK_UN);
    ::close(dfd);
    throw;
  }
  ::flock(dfd, LOCK_UN);
  ::close(dfd);
  published_ = true;
}

void OutputDir::publish_json(const std::string& name, const nlohmann::json& j) const {
  check_finite(j, name);
  publish(name, j.dump(2) + "\n");
}

void OutputDir::on_signal(SignalFiles files) const {
  std::lock_guard<std::mutex> lock(live().mutex);
  live().signal_files = std::move(files);
}

bool OutputDir::plot(const std::string& picture, const std::string& script) const {
  if (staging_.empty()) throw std::logic_error("OutputDir::plot before open()");
  const std::string tmp_pic = "." + picture + ".part";
  const std::string gp = picture.substr(0, picture.rfind('.')) + ".gp";
  const std::string log_name = ".gnuplot.log";
  write(gp, "OUT = '" + tmp_pic + "'\n" + script);

  posix_spawn_file_actions_t fa;
  posix_spawnattr_t attr;
  posix_spawn_file_actions_init(&fa);
  posix_spawnattr_init(&attr);
  posix_spawn_file_actions_addchdir_np(&fa, staging_.c_str());
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, log_name.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  sigset_t none, defaults;
  sigemptyset(&none);
  sigemptyset(&defaults);
  for (int s : {SIGTERM, SIGINT, SIGHUP, SIGPIPE}) sigaddset(&defaults, s);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  // Its own process group, so that ending it ends whatever it started too.
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETPGROUP);
  std::string arg0 = "gnuplot", arg1 = gp;
  char* argv[] = {arg0.data(), arg1.data(), nullptr};
  pid_t pid = 0;
  int rc;
  {
    std::lock_guard<std::mutex> lock(live().mutex);
    rc = posix_spawnp(&pid, "gnuplot", &fa, &attr, argv, environ);
    if (rc == 0) live().child = pid;
  }
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  if (rc == ENOENT) {
    std::clog << "warning: gnuplot not found; " << picture << " not drawn\n";
    return false;
  }
  if (rc != 0) throw std::runtime_error("cannot start gnuplot: " + errno_text(rc));
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  {
    std::lock_guard<std::mutex> lock(live().mutex);
    live().child = 0;
  }
  const fs::path log_path = fs::path(staging_) / log_name;
  std::string log_text;
  {
    std::ifstream log(log_path);
    std::stringstream ss;
    ss << log.rdbuf();
    log_text = ss.str();
  }
  std::error_code ec;
  fs::remove(log_path, ec);
  const bool drawn = fs::exists(fs::path(staging_) / tmp_pic);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || !drawn) {
    fs::remove(fs::path(staging_) / tmp_pic, ec);
    std::string how = WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status))
                                        : WIFSIGNALED(status) ? "signal " + std::to_string(WTERMSIG(status)) : "";
    if (!drawn && how == "exit status 0") how = "no picture written";
    throw std::runtime_error("gnuplot failed on " + gp + " (" + how + ")" + (log_text.empty() ? "" : ": " + one_line(log_text)));
  }
  {
    std::lock_guard<std::mutex> lock(live().mutex);
    fs::rename(fs::path(staging_) / tmp_pic, fs::path(staging_) / picture);
    if (std::find(names_.begin(), names_.end(), picture) == names_.end()) names_.push_back(picture);
  }
  return true;
}

void OutputDir::commit() {
  if (staging_.empty() || committed_) return;
  std::lock_guard<std::mutex> lock(live().mutex);
  // One commit at a time per directory: flock on DIR itself (no lock file to leave behind).
  const int dfd = ::open(dir_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0) throw std::runtime_error("cannot open " + dir_ + ": " + errno_text(errno));
  while (::flock(dfd, LOCK_EX) != 0 && errno == EINTR) {
  }
  const std::vector<std::string> old = read_manifest(dir_);
  std::string error;
  for (const auto& name : names_) {
    std::error_code ec;
    fs::rename(fs::path(staging_) / name, fs::path(dir_) / name, ec);
    if (ec && error.empty()) error = "cannot move " + name + " into " + dir_ + ": " + ec.message();
  }
  const std::set<std::string> now(names_.begin(), names_.end());
  for (const auto& name : old)
    if (plain_name(name) && !now.count(name) && name.rfind(".neutral_curve", 0) != 0) ::unlink((fs::path(dir_) / name).c_str());
  {
    std::ofstream m(fs::path(staging_) / kManifest);
    m << manifest_text(names_);
  }
  std::error_code ec;
  fs::rename(fs::path(staging_) / kManifest, fs::path(dir_) / kManifest, ec);
  fs::remove_all(staging_, ec);
  ::flock(dfd, LOCK_UN);
  ::close(dfd);
  live().staging.clear();
  live().created.clear();
  live().published.clear();
  live().signal_files = nullptr;
  staging_.clear();
  committed_ = true;
  if (!error.empty()) throw std::runtime_error(error);
}

void OutputDir::discard() noexcept {
  if (staging_.empty()) return;
  try {
    std::lock_guard<std::mutex> lock(live().mutex);
    remove_staging(staging_, created_);
    live().staging.clear();
    live().created.clear();
    live().published.clear();
    live().signal_files = nullptr;
  } catch (...) {
  }
  staging_.clear();
  names_.clear();
}

std::vector<std::string> OutputDir::written() const {
  std::vector<std::string> out;
  for (const auto& n : names_) out.push_back((fs::path(dir_) / n).string());
  return out;
}

// The signal's number, from its handler to the thread that stops the run.
int signal_pipe[2] = {-1, -1};
extern "C" void forward_signal(int sig) {
  const int saved = errno;
  const unsigned char b = static_cast<unsigned char>(sig);
  if (::write(signal_pipe[1], &b, 1) < 0) {
  }
  errno = saved;
}

void install_signal_handlers() {
  static bool installed = false;
  if (installed) return;
  installed = true;
  // A handler, not a blocked mask and sigwait: threads that libraries start before main
  // (OpenBLAS's) have the signals unblocked, and a SIGTERM delivered to one of them under the
  // default action killed the run with nothing cleaned up. The handler runs on whichever thread
  // the signal reaches and only writes its number to a pipe (async-signal-safe). A SIGTERM or
  // SIGINT ignored by whoever started us (a shell's background job) is taken all the same; an
  // ignored SIGHUP (nohup) stays ignored.
  if (::pipe(signal_pipe) != 0) throw std::runtime_error(std::string("signal pipe: ") + std::strerror(errno));
  ::fcntl(signal_pipe[0], F_SETFD, FD_CLOEXEC);
  ::fcntl(signal_pipe[1], F_SETFD, FD_CLOEXEC);
  struct sigaction sa {};
  sa.sa_handler = forward_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  for (int s : {SIGTERM, SIGINT, SIGHUP}) {
    struct sigaction old {};
    ::sigaction(s, nullptr, &old);
    if (s == SIGHUP && old.sa_handler == SIG_IGN) continue;
    ::sigaction(s, &sa, nullptr);
  }
  live();
  std::thread([] {
    unsigned char b = 0;
    while (::read(signal_pipe[0], &b, 1) != 1) {
    }
    const int sig = b;
    Live& l = live();
    l.mutex.lock();  // kept: no write, plot or commit starts after this
    if (l.child > 0) {
      ::kill(-l.child, SIGTERM);
      const auto t0 = std::chrono::steady_clock::now();
      while (::waitpid(l.child, nullptr, WNOHANG) == 0) {
        if (std::chrono::steady_clock::now() - t0 > std::chrono::milliseconds(300)) {
          ::kill(-l.child, SIGKILL);
          ::waitpid(l.child, nullptr, 0);
          break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
    }
    // A run that published partial results leaves them, with what its signal files say.
    const bool partial = !l.staging.empty() && !l.published.empty();
    if (partial && l.signal_files) {
      try {
        for (const auto& [name, content] : l.signal_files(sig)) publish_locked(l, name, content);
      } catch (...) {
        // the last published files stay as they were
      }
    }
    remove_staging(l.staging, partial ? std::vector<std::string>() : l.created);
    const std::string msg = std::string("neutral_curve: stopped by ") + (sig == SIGTERM ? "SIGTERM" : sig == SIGINT ? "SIGINT" : "SIGHUP") +
                            (l.staging.empty() ? ""
                             : partial     ? "; the partial results are in " + l.dir + " (summary.json says where it stopped)"
                                           : "; the output directory is as it was") +
                            "\n";
    if (::write(STDERR_FILENO, msg.data(), msg.size()) < 0) {
    }
    ::_exit(128 + sig);
  }).detach();
}

}  // namespace nc
