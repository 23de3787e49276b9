// core/: hashing against published test vectors, the parallel-for and the
// thread budget rule.
#include "core/Error.h"
#include "core/FileHash.h"
#include "core/Hash.h"
#include "core/ParallelFor.h"
#include "core/SeededRng.h"
#include "core/Spearman.h"
#include "core/ThreadBudget.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <chrono>
#include <fstream>
#include <stdexcept>
#include <thread>
#include <vector>

namespace navbench {
namespace {

TEST(Hash, Fnv1aMatchesPublishedVectors) {
  // FNV-1a 64-bit test vectors (Fowler/Noll/Vo).
  EXPECT_EQ(fnv1a(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(fnv1a("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(fnv1a("foobar"), 0x85944171f73967e8ull);
  // Fields are separated: ("ab", "c") and ("a", "bc") differ.
  EXPECT_NE(Fnv1a().add("ab").add("c").value(), Fnv1a().add("a").add("bc").value());
}

TEST(Hash, FileFingerprintIsTheBytesHashInHex) {
  const std::string path = ::testing::TempDir() + "navbench_filehash_a.txt";
  std::ofstream(path, std::ios::binary) << "a";
  EXPECT_EQ(fileFnv1aHex(path), "af63dc4c8601ec8c");  // FNV-1a 64 of "a", published vector
  try {
    fileFnv1aHex(path + ".missing");
    FAIL() << "a missing file was hashed";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(".missing"), std::string::npos) << e.what();
  }
}

TEST(SeededRng, MixSeedIsSplitmix64) {
  // splitmix64 outputs for state 0 (first value of the reference generator).
  EXPECT_EQ(mixSeed(0), 0xe220a8397b1dcdafull);
}

TEST(ParallelFor, VisitsEveryIndexOnceOnAnyThreadCount) {
  for (int threads : {1, 2, 5}) {
    std::vector<std::atomic<int>> hits(1000);
    parallelFor(hits.size(), threads, [&](size_t i) { ++hits[i]; });
    for (const auto& h : hits) ASSERT_EQ(h.load(), 1) << threads;
  }
}

TEST(ParallelFor, RethrowsTheFirstErrorAndStopsHandingOut) {
  // Items after the failing one wait until it has thrown (and a little
  // longer, for the hand-out to see it), so the check does not depend on
  // how the threads are scheduled.
  std::atomic<int> ran{0};
  std::atomic<bool> thrown{false};
  EXPECT_THROW(parallelFor(10000, 2,
                           [&](size_t i) {
                             ++ran;
                             if (i == 3) {
                               thrown = true;
                               throw std::runtime_error("boom");
                             }
                             if (i < 3) return;
                             const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(5);
                             while (!thrown && std::chrono::steady_clock::now() < give_up)
                               std::this_thread::sleep_for(std::chrono::milliseconds(1));
                             std::this_thread::sleep_for(std::chrono::milliseconds(20));
                           }),
               std::runtime_error);
  EXPECT_LT(ran.load(), 10);
}

TEST(ThreadBudget, WorkersTimesComputeThreadsFitTheCores) {
  EXPECT_EQ(planThreadBudget(0, 0, 8).workers, 8);
  EXPECT_EQ(planThreadBudget(0, 0, 8).per_worker, 1);
  EXPECT_EQ(planThreadBudget(2, 0, 8).per_worker, 4);
  EXPECT_EQ(planThreadBudget(3, 0, 8).per_worker, 2);  // 3 x 2 <= 8
  EXPECT_EQ(planThreadBudget(16, 0, 8).per_worker, 1);
  // What the user sets is kept, even oversubscribed.
  EXPECT_EQ(planThreadBudget(2, 6, 8).per_worker, 6);
  EXPECT_EQ(planThreadBudget(0, 4, 8).workers, 8);
}

}  // namespace
}  // namespace navbench

TEST(Spearman, TiesTakeTheirMeanRank) {
  // y's ranks 1, 2, 3.5, 5, 3.5: rho = 8 / sqrt(10 * 9.5), by hand.
  EXPECT_EQ(navbench::averageRanks({5, 6, 7, 8, 7}), (std::vector<double>{1, 2, 3.5, 5, 3.5}));
  EXPECT_NEAR(navbench::spearman({1, 2, 3, 4, 5}, {5, 6, 7, 8, 7}), 8.0 / std::sqrt(95.0), 1e-12);
  EXPECT_NEAR(navbench::spearman({1, 2, 3}, {30, 20, 10}), -1.0, 1e-12);
  EXPECT_EQ(navbench::spearman({1, 2, 3}, {4, 4, 4}), 0.0);
  EXPECT_THROW(navbench::spearman({1}, {1}), navbench::Error);
  EXPECT_THROW(navbench::spearman({1, NAN}, {1, 2}), navbench::Error);
}
