// The studies' seed loop: results in seed order whatever the threads, a failing seed named, the
// thread count checked, and a worker the system cannot start an error rather than a terminate.

#include "camnet/experiment/seed_runner.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "thread_starvation.h"

namespace camnet {
namespace {

using ::testing::HasSubstr;

TEST(RunSeeds, ResultsComeInSeedOrderOnAnyNumberOfThreads) {
  for (int threads : {1, 3, 8}) {
    const std::vector<int> r = RunSeeds<int>(20, 5, threads, [](int seed) { return seed * seed; });
    ASSERT_EQ(r.size(), 20u);
    for (int i = 0; i < 20; ++i) EXPECT_EQ(r[i], (5 + i) * (5 + i));
  }
}

TEST(RunSeeds, AFailingSeedIsNamedAfterTheOthersRan) {
  std::atomic<int> ran{0};
  try {
    RunSeeds<int>(10, 1, 2, [&](int seed) {
      ++ran;
      if (seed == 7) throw std::runtime_error("bad seed");
      return seed;
    });
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("seed 7: bad seed"));
  }
  EXPECT_EQ(ran.load(), 10);
}

TEST(RunSeeds, RefusesThreadAndSeedCountsOutOfRange) {
  auto one = [](int seed) { return seed; };
  EXPECT_THROW(RunSeeds<int>(5, 1, 0, one), std::invalid_argument);
  EXPECT_THROW(RunSeeds<int>(5, 1, 100000, one), std::invalid_argument);
  EXPECT_THROW(RunSeeds<int>(0, 1, 2, one), std::invalid_argument);
  try {
    RunSeeds<int>(5, 1, 100000, one);
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("threads = 100000: must be in [1, 256]"));
  }
}

TEST(RunSeeds, AThreadThatCannotStartIsAnErrorNotATerminate) {
  if (!testing::kCanStarveThreads) GTEST_SKIP() << "address-space caps do not work under ASan";
  std::atomic<int> ran{0};
  auto slow = [&](int seed) {
    ++ran;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return seed;
  };
  bool threw = false;
  {
    testing::ThreadStarvation starve;
    ASSERT_TRUE(starve.active());
    try {
      RunSeeds<int>(1000, 1, 200, slow);
    } catch (const std::runtime_error& e) {
      threw = true;
      EXPECT_THAT(e.what(), HasSubstr("running the seeds: cannot start thread"));
    }
  }
  EXPECT_TRUE(threw);
  EXPECT_LT(ran.load(), 1000);  // the running workers took no new seed after the failure
}

}  // namespace
}  // namespace camnet
