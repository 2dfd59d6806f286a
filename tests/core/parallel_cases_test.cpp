// run_cases in one process (parallel_cases.hpp): bytes back in case order whatever the thread
// count, the queue in falling cost, and a failure reported as a serial run would meet it.
#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "neutral/core/parallel_cases.hpp"

namespace nc {
namespace {

std::string square(std::size_t i) { return std::to_string(i * i); }

TEST(ParallelCases, ResultsInCaseOrderForAnyThreadCount) {
  for (int threads : {1, 2, 5}) {
    CaseOptions o;
    o.threads = threads;
    const auto r = run_cases(7, square, o);
    ASSERT_EQ(r.size(), 7u);
    for (std::size_t i = 0; i < 7; ++i) EXPECT_EQ(r[i], square(i)) << threads << " threads";
  }
  EXPECT_TRUE(run_cases(0, square).empty());
}

// One thread takes the queue in falling cost, ties in case order: 1 (cost 5), 3 (5), 0 (2), 2 (1).
TEST(ParallelCases, QueueInFallingCost) {
  std::vector<std::size_t> taken;
  CaseOptions o;
  o.threads = 1;
  o.cost = {2, 5, 1, 5};
  run_cases(4, [&](std::size_t i) { taken.push_back(i); return std::string(); }, o);
  EXPECT_EQ(taken, (std::vector<std::size_t>{1, 3, 0, 2}));
}

// in_order: done sees 0, 1, 2, ... although the costs make case 3 finish first.
TEST(ParallelCases, DoneInCaseOrder) {
  std::vector<std::size_t> seen;
  CaseOptions o;
  o.threads = 2;
  o.cost = {1, 2, 3, 4};
  o.in_order = true;
  o.done = [&](std::size_t i, const std::string& b) {
    EXPECT_EQ(b, square(i));
    seen.push_back(i);
  };
  run_cases(4, square, o);
  EXPECT_EQ(seen, (std::vector<std::size_t>{0, 1, 2, 3}));
}

// Cases 2 and 4 of 6 fail: the message is case 2's (where a serial run stops), every case
// before it ran, and on one thread none after it started.
TEST(ParallelCases, FirstFailureInCaseOrder) {
  for (int threads : {1, 3}) {
    std::mutex m;
    std::vector<char> ran(6, 0);
    CaseOptions o;
    o.threads = threads;
    auto compute = [&](std::size_t i) {
      {
        std::lock_guard<std::mutex> lock(m);
        ran[i] = 1;
      }
      if (i == 2 || i == 4) throw std::runtime_error("case " + std::to_string(i) + " failed");
      return square(i);
    };
    try {
      run_cases(6, compute, o);
      ADD_FAILURE() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "case 2 failed");
    }
    EXPECT_TRUE(ran[0] && ran[1] && ran[2]);
    if (threads == 1) EXPECT_FALSE(ran[3] || ran[4] || ran[5]);
  }
}

}  // namespace
}  // namespace nc
