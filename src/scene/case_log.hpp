#pragma once
// The log of a scene's independent cases (parallel_cases.hpp) as a serial run prints it: case
// i's lines go to the log as they come while every earlier case is done (so a serial run, one
// case at a time, prints as it goes), and are held while an earlier one runs, to be printed
// when it is done. A case computed on another rank arrives whole, with its result.
#include <cstddef>
#include <memory>
#include <mutex>
#include <ostream>
#include <string>
#include <vector>

namespace nc {

class CaseLog {
 public:
  CaseLog(std::ostream& log, std::size_t n);
  ~CaseLog();
  // Case i's stream, for the thread computing it here; text(i) is all it was given.
  std::ostream& stream(std::size_t i) { return *streams_.at(i); }
  std::string text(std::size_t i) const;
  // Case i is done, with its whole log `text` (from here or from another rank): what of it was
  // not printed yet is printed, then the next case's held lines. Call in case order.
  void done(std::size_t i, const std::string& text);

 private:
  class Buf;
  void append(std::size_t i, const char* s, std::size_t n);
  void flush();
  std::ostream& log_;
  mutable std::mutex m_;
  std::size_t front_ = 0;  // the first case not done
  std::vector<std::string> text_;
  std::vector<std::size_t> printed_;  // characters of text_[i] already in the log
  std::vector<std::unique_ptr<Buf>> bufs_;
  std::vector<std::unique_ptr<std::ostream>> streams_;
};

}  // namespace nc
