#include "case_log.hpp"

#include <streambuf>

namespace nc {

// Unbuffered: every write reaches CaseLog at once, so a line is never split between threads.
class CaseLog::Buf : public std::streambuf {
 public:
  Buf(CaseLog& owner, std::size_t i) : owner_(owner), i_(i) {}

 protected:
  int overflow(int c) override {
    if (c == traits_type::eof()) return traits_type::not_eof(c);
    const char ch = traits_type::to_char_type(c);
    owner_.append(i_, &ch, 1);
    return c;
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    owner_.append(i_, s, static_cast<std::size_t>(n));
    return n;
  }
  int sync() override {
    owner_.flush();
    return 0;
  }

 private:
  CaseLog& owner_;
  std::size_t i_;
};

CaseLog::CaseLog(std::ostream& log, std::size_t n) : log_(log), text_(n), printed_(n, 0) {
  for (std::size_t i = 0; i < n; ++i) {
    bufs_.push_back(std::make_unique<Buf>(*this, i));
    streams_.push_back(std::make_unique<std::ostream>(bufs_.back().get()));
  }
}

CaseLog::~CaseLog() = default;

std::string CaseLog::text(std::size_t i) const {
  std::lock_guard<std::mutex> lock(m_);
  return text_.at(i);
}

void CaseLog::append(std::size_t i, const char* s, std::size_t n) {
  std::lock_guard<std::mutex> lock(m_);
  text_[i].append(s, n);
  if (i != front_) return;
  log_.write(s, static_cast<std::streamsize>(n));
  printed_[i] = text_[i].size();
}

void CaseLog::flush() {
  std::lock_guard<std::mutex> lock(m_);
  log_.flush();
}

void CaseLog::done(std::size_t i, const std::string& text) {
  std::lock_guard<std::mutex> lock(m_);
  if (printed_[i] < text.size()) log_ << text.substr(printed_[i]);
  printed_[i] = text.size();
  front_ = i + 1;
  if (front_ < text_.size()) {
    log_ << text_[front_].substr(printed_[front_]);
    printed_[front_] = text_[front_].size();
  }
  log_.flush();
}

}  // namespace nc
