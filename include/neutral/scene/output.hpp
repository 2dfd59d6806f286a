#pragma once
// Result files of one run, written as a set.
//
// open() checks the output directory before any computation (created if missing; refused if
// it is not a directory or not writable) and makes a private staging directory inside it,
// DIR/.neutral_curve-run.XXXXXX (mkdtemp: concurrent runs into one DIR never share a name).
// Every file of the run, and gnuplot's picture, is written there under its final name.
// commit() moves them into DIR under an exclusive lock of DIR and removes the files of the
// previous run that this one did not write (DIR/.neutral_curve.manifest lists the files of
// the last committed run), so DIR holds the files of one run, never a mix. discard() (a
// failed run, or a signal) removes the staging directory and leaves DIR as it was.
//
// A long run may keep its partial results instead (the neutral curve's traced part):
// publish() puts one file into DIR at once, by one rename (a reader sees the old file or the
// new one, never part of one); its first call removes the previous run's files, so DIR never
// mixes runs then either. on_signal() names the files a signal leaves there.
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace nc {

// An unusable output directory (exit status 2): the message names --out.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class OutputDir {
 public:
  // `label` names the directory in messages, e.g. "--out out/x".
  explicit OutputDir(std::string dir, std::string label = "");
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  const std::string& path() const { return dir_; }
  // Creates DIR if needed and the staging directory in it; throws OutputError.
  void open();
  // Writes `content` to the staging directory as `name` (a plain file name).
  void write(const std::string& name, const std::string& content) const;
  // The same for a JSON document, refusing (std::runtime_error naming the key) any non-finite
  // number in it: nlohmann would write NaN as null.
  void write_json(const std::string& name, const nlohmann::json& j) const;
  // Runs gnuplot (argument vector, no shell, its working directory the staging directory) on
  // `script`, which must write to the file named by the variable OUT, and stages the picture
  // as `picture`; the script is staged as NAME.gp. Returns false with a warning if gnuplot is
  // not installed; throws std::runtime_error with gnuplot's message if it fails.
  bool plot(const std::string& picture, const std::string& script) const;
  // Writes `content` into DIR as `name` now (DIR/.name.part, then renamed), listed in the
  // manifest; the first call removes the files of the previous run. commit() still moves the
  // staged files in as the final set.
  void publish(const std::string& name, const std::string& content) const;
  void publish_json(const std::string& name, const nlohmann::json& j) const;
  bool published() const { return published_; }
  // What a signal leaves in DIR once something was published: the watcher calls `files` with
  // the signal number (holding the output lock: `files` must not write through this class)
  // and publishes each (name, content) it returns before it exits. Replaces the last one.
  using SignalFiles = std::function<std::vector<std::pair<std::string, std::string>>(int)>;
  void on_signal(SignalFiles files) const;
  // Moves the staged files into DIR as the new result set (see above).
  void commit();
  // Removes the staging directory, and DIR itself if open() created it and it is still empty.
  void discard() noexcept;
  bool committed() const { return committed_; }
  // Final paths (DIR/name) of the files written, in order.
  std::vector<std::string> written() const;

  static constexpr const char* kManifest = ".neutral_curve.manifest";
  static constexpr const char* kStagingPrefix = ".neutral_curve-run.";

 private:
  std::string dir_, label_, staging_;
  std::vector<std::string> created_;  // directories open() created, outermost first
  mutable std::vector<std::string> names_;
  bool committed_ = false;
  mutable bool published_ = false;
};

// Checks DIR without creating anything (neutral_curve --check): it must be a writable
// directory, or not exist below a writable directory. Throws OutputError.
void check_output_path(const std::string& dir, const std::string& label);

// SIGTERM, SIGINT and SIGHUP: blocked in every thread and taken by a watcher thread, which
// ends a running gnuplot, publishes the run's signal files if it has any (on_signal), removes
// the open staging directory and exits 128 + signal at once.
// Call at the start of main, before any thread is created.
void install_signal_handlers();

// Number formatting for CSV/JSON: full double precision, and a refusal to write NaN.
std::string num(double v);

}  // namespace nc
