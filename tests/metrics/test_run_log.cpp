// RunLog: append/read round trip, a truncated last line detected, cut and
// redone, corruption reported by file and line, concurrent appends, resume set.
#include "metrics/RunLog.h"
#include "core/Error.h"
#include "metrics/MetricsFixtures.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <thread>

using namespace navbench::metrics;
using navbench::testing::record;
using navbench::testing::ScratchDir;

namespace {
const RunLog::Options kNoSync{false};

std::string slurp(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void appendRaw(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::app);
  out << text;
}

std::string errorOf(const std::filesystem::path& file) {
  try {
    readRunLog(file);
  } catch (const navbench::Error& e) {
    return e.what();
  }
  return "";
}

std::vector<EpisodeResult> threeRecords() {
  return {record("oracle", PathType::Straight, Difficulty::Easy, "1", true, 0.9),
          record("oracle", PathType::Straight, Difficulty::Easy, "2", false, 0.0),
          record("oracle", PathType::Curved, Difficulty::Hard, "1", true, 0.5)};
}
}  // namespace

TEST(RunLog, AppendReadRoundTrip) {
  ScratchDir dir("runlog_roundtrip");
  const auto records = threeRecords();
  {
    RunLog log(dir.path() / "run", RunLog::Mode::Create, kNoSync);
    for (const auto& r : records) EXPECT_TRUE(log.append(r));
    EXPECT_EQ(log.appended(), 3u);
  }
  const std::string text = slurp(dir.path() / "run" / kRunLogFileName);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 3);
  const RunLogContents back = readRunDir(dir.path() / "run");
  ASSERT_EQ(back.records.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_TRUE(sameRecord(back.records[i], records[i])) << i;
  EXPECT_FALSE(back.truncated_tail);
  EXPECT_EQ(back.duplicates, 0u);
  EXPECT_EQ(back.good_bytes, text.size());
  EXPECT_TRUE(back.finished(records[2].key()));
  EXPECT_FALSE(back.finished(episodeKey("oracle", PathType::Curved, Difficulty::Hard, "home_00", "2")));
}

TEST(RunLog, CreateRefusesALogWithRecords) {
  ScratchDir dir("runlog_create");
  {
    RunLog log(dir.path(), RunLog::Mode::Create, kNoSync);
    log.append(threeRecords()[0]);
  }
  try {
    RunLog again(dir.path(), RunLog::Mode::Create, kNoSync);
    FAIL() << "expected an error";
  } catch (const navbench::Error& e) {
    EXPECT_NE(std::string(e.what()).find("episodes.jsonl"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("resume"), std::string::npos) << e.what();
  }
}

TEST(RunLog, TruncatedLastLineIsReportedCutAndRedone) {
  ScratchDir dir("runlog_truncated");
  const auto records = threeRecords();
  {
    RunLog log(dir.path(), RunLog::Mode::Create, kNoSync);
    log.append(records[0]);
    log.append(records[1]);
  }
  const auto file = dir.path() / kRunLogFileName;
  const std::size_t good_size = slurp(file).size();
  // A kill in the middle of writing the third record.
  const std::string third = toJsonLine(records[2]);
  appendRaw(file, third.substr(0, third.size() / 2));

  const RunLogContents seen = readRunLog(file);
  EXPECT_EQ(seen.records.size(), 2u);
  ASSERT_TRUE(seen.truncated_tail);
  EXPECT_NE(seen.truncated_tail->find("episodes.jsonl:3"), std::string::npos) << *seen.truncated_tail;
  EXPECT_EQ(seen.good_bytes, good_size);
  EXPECT_FALSE(seen.finished(records[2].key()));  // the caller redoes it

  {
    RunLog log(dir.path(), RunLog::Mode::Resume, kNoSync);
    EXPECT_EQ(log.existing().records.size(), 2u);
    EXPECT_TRUE(log.existing().truncated_tail);
    EXPECT_EQ(slurp(file).size(), good_size);  // fragment cut before appending
    EXPECT_TRUE(log.append(records[2]));
  }
  const RunLogContents after = readRunLog(file);
  EXPECT_FALSE(after.truncated_tail);
  ASSERT_EQ(after.records.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_TRUE(sameRecord(after.records[i], records[i])) << i;
}

TEST(RunLog, CompleteRecordWithoutNewlineStillCountsAsInFlight) {
  ScratchDir dir("runlog_nonewline");
  const auto file = dir.path() / kRunLogFileName;
  appendRaw(file, toJsonLine(threeRecords()[0]) + "\n" + toJsonLine(threeRecords()[1]));
  const RunLogContents seen = readRunLog(file);
  EXPECT_EQ(seen.records.size(), 1u);
  EXPECT_TRUE(seen.truncated_tail);
}

TEST(RunLog, CorruptLineIsAnErrorNamingFileAndLine) {
  ScratchDir dir("runlog_corrupt");
  const auto file = dir.path() / kRunLogFileName;
  const auto records = threeRecords();
  appendRaw(file, toJsonLine(records[0]) + "\n{\"episode_id\": \n" + toJsonLine(records[1]) + "\n");
  const std::string message = errorOf(file);
  EXPECT_NE(message.find("episodes.jsonl:2"), std::string::npos) << message;
  // A complete (newline-terminated) bad last line is corruption too, not a kill.
  std::filesystem::remove(file);
  appendRaw(file, toJsonLine(records[0]) + "\nnot json\n");
  EXPECT_NE(errorOf(file).find("episodes.jsonl:2"), std::string::npos) << errorOf(file);
  // Valid JSON with a missing field: the line and the field are named.
  std::filesystem::remove(file);
  auto j = nlohmann::json::parse(toJsonLine(records[0]));
  j.erase("steps");
  appendRaw(file, "\n" + j.dump() + "\n");
  const std::string missing = errorOf(file);
  EXPECT_NE(missing.find("episodes.jsonl:2"), std::string::npos) << missing;
  EXPECT_NE(missing.find("'steps'"), std::string::npos) << missing;
  EXPECT_THROW(RunLog(dir.path(), RunLog::Mode::Resume, kNoSync), navbench::Error);
}

TEST(RunLog, MissingFilesAreNamed) {
  ScratchDir dir("runlog_missing");
  EXPECT_NE(errorOf(dir.path() / "nope.jsonl").find("nope.jsonl"), std::string::npos);
  EXPECT_TRUE(readRunLog(dir.path() / "nope.jsonl", /*missing_ok=*/true).records.empty());
  try {
    readRunDir(dir.path() / "no_such_run");
    FAIL();
  } catch (const navbench::Error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_run"), std::string::npos);
  }
}

TEST(RunLog, DuplicatesKeepTheFirst) {
  ScratchDir dir("runlog_dup");
  const auto file = dir.path() / kRunLogFileName;
  auto first = record("a", PathType::Straight, Difficulty::Medium, "5", true, 0.7);
  auto second = first;
  second.spl = 0.2;
  appendRaw(file, toJsonLine(first) + "\n" + toJsonLine(second) + "\n");
  const RunLogContents seen = readRunLog(file);
  ASSERT_EQ(seen.records.size(), 1u);
  EXPECT_DOUBLE_EQ(seen.records[0].spl, 0.7);
  EXPECT_EQ(seen.duplicates, 1u);

  RunLog log(dir.path(), RunLog::Mode::Resume, kNoSync);
  EXPECT_FALSE(log.append(second));  // already recorded: not written again
  EXPECT_EQ(readRunLog(file).duplicates, 1u);
}

TEST(RunLog, ConcurrentAppendsAllLandIntact) {
  ScratchDir dir("runlog_threads");
  constexpr int kThreads = 8, kPerThread = 60;
  {
    RunLog log(dir.path(), RunLog::Mode::Create, kNoSync);
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t) {
      threads.emplace_back([&log, t] {
        for (int i = 0; i < kPerThread; ++i) {
          auto r = record("agent", i % 2 ? PathType::Curved : PathType::Straight,
                          static_cast<Difficulty>(i % 3), std::to_string(t * 1000 + i), i % 4 == 0,
                          i % 4 == 0 ? 0.5 : 0.0);
          r.message = std::string(200 + i, 'x');  // long lines make interleaving visible
          log.append(r);
        }
      });
    }
    for (auto& th : threads) th.join();
    EXPECT_EQ(log.appended(), static_cast<std::size_t>(kThreads * kPerThread));
  }
  const RunLogContents seen = readRunLog(dir.path() / kRunLogFileName);
  EXPECT_FALSE(seen.truncated_tail);
  EXPECT_EQ(seen.duplicates, 0u);
  ASSERT_EQ(seen.records.size(), static_cast<std::size_t>(kThreads * kPerThread));
  for (int t = 0; t < kThreads; ++t) {
    for (int i = 0; i < kPerThread; ++i) {
      const auto key = episodeKey("agent", i % 2 ? PathType::Curved : PathType::Straight,
                                  static_cast<Difficulty>(i % 3), "home_00",
                                  std::to_string(t * 1000 + i));
      EXPECT_TRUE(seen.finished(key)) << key;
    }
  }
}

TEST(RunLog, FsyncModeWrites) {
  ScratchDir dir("runlog_fsync");
  {
    RunLog log(dir.path(), RunLog::Mode::Create);  // default options: fsync each record
    log.append(threeRecords()[0]);
  }
  EXPECT_EQ(readRunDir(dir.path()).records.size(), 1u);
}
