#include "idcal/core/run_directory.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "idcal/core/error.h"

namespace idcal {
namespace {
namespace fs = std::filesystem;

// Gives each test its own scratch directory (tests may run in parallel processes).
class RunDirectoryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    root_ = fs::temp_directory_path() /
            ("idcal_run_directory_test-" + std::to_string(::getpid()) + "-" + info->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  static std::string ReadAll(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }

  static void WriteText(const fs::path& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
  }

  // Names of the entries of root_, sorted.
  std::vector<std::string> RootEntries() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(root_)) {
      names.push_back(entry.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
  }

  fs::path root_;
};

TEST_F(RunDirectoryTest, CommitMovesCompleteDirectoryIntoPlace) {
  const std::string final_path = (root_ / "run").string();
  RunDirectory run = RunDirectory::Create(final_path, false);
  EXPECT_EQ(run.final_path(), final_path);
  const std::string prefix = final_path + ".tmp-" + std::to_string(::getpid()) + "-";
  EXPECT_EQ(run.staging_path().compare(0, prefix.size(), prefix), 0) << run.staging_path();
  EXPECT_TRUE(fs::is_directory(run.staging_path()));
  EXPECT_EQ(run.Path("a.json"), run.staging_path() + "/a.json");

  run.WriteFile("a.json", "{}\n");
  run.WriteFile("sub/b.csv", "x,y\n1,2\n");
  // Nothing is visible at the final path before Commit.
  EXPECT_FALSE(fs::exists(final_path));
  EXPECT_FALSE(fs::exists(run.Path("a.json.part")));
  EXPECT_EQ(ReadAll(run.Path("a.json")), "{}\n");

  const std::string staging = run.staging_path();
  run.Commit();
  EXPECT_TRUE(run.committed());
  EXPECT_FALSE(fs::exists(staging));
  EXPECT_EQ(ReadAll(fs::path(final_path) / "a.json"), "{}\n");
  EXPECT_EQ(ReadAll(fs::path(final_path) / "sub" / "b.csv"), "x,y\n1,2\n");
  EXPECT_EQ(RootEntries(), std::vector<std::string>{"run"});
  EXPECT_THROW(run.Commit(), std::logic_error);
  EXPECT_THROW(run.WriteFile("c", ""), std::logic_error);
}

TEST_F(RunDirectoryTest, RefusesNonEmptyDirectoryWithoutForce) {
  const fs::path final_path = root_ / "run";
  fs::create_directories(final_path);
  WriteText(final_path / "old.txt", "old");
  try {
    RunDirectory::Create(final_path.string(), false);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), final_path.string());
    EXPECT_EQ(e.line(), 0);
    EXPECT_NE(std::string(e.what()).find(final_path.string()), std::string::npos);
    EXPECT_NE(e.message().find("--force"), std::string::npos);
  }
  EXPECT_EQ(ReadAll(final_path / "old.txt"), "old");
  EXPECT_EQ(RootEntries(), std::vector<std::string>{"run"});  // no staging directory left
}

TEST_F(RunDirectoryTest, RefusesExistingFileWithoutForce) {
  const fs::path final_path = root_ / "run";
  WriteText(final_path, "a file");
  EXPECT_THROW(RunDirectory::Create(final_path.string(), false), InputError);
  EXPECT_EQ(ReadAll(final_path), "a file");
}

TEST_F(RunDirectoryTest, ForceReplacesNonEmptyDirectory) {
  const fs::path final_path = root_ / "run";
  fs::create_directories(final_path);
  WriteText(final_path / "old.txt", "old");
  RunDirectory run = RunDirectory::Create(final_path.string(), true);
  run.WriteFile("new.txt", "new");
  // The old content stays intact until Commit.
  EXPECT_EQ(ReadAll(final_path / "old.txt"), "old");
  EXPECT_FALSE(fs::exists(final_path / "new.txt"));
  run.Commit();
  EXPECT_FALSE(fs::exists(final_path / "old.txt"));
  EXPECT_EQ(ReadAll(final_path / "new.txt"), "new");
  EXPECT_EQ(RootEntries(), std::vector<std::string>{"run"});  // the .old- directory is gone
}

TEST_F(RunDirectoryTest, ForceReplacesFile) {
  const fs::path final_path = root_ / "run";
  WriteText(final_path, "a file");
  RunDirectory run = RunDirectory::Create(final_path.string(), true);
  run.WriteFile("new.txt", "new");
  run.Commit();
  EXPECT_TRUE(fs::is_directory(final_path));
  EXPECT_EQ(ReadAll(final_path / "new.txt"), "new");
  EXPECT_EQ(RootEntries(), std::vector<std::string>{"run"});
}

TEST_F(RunDirectoryTest, EmptyExistingDirectoryIsReplacedWithoutForce) {
  const fs::path final_path = root_ / "run";
  fs::create_directories(final_path);
  RunDirectory run = RunDirectory::Create(final_path.string(), false);
  run.WriteFile("x.txt", "x");
  run.Commit();
  EXPECT_EQ(ReadAll(final_path / "x.txt"), "x");
  EXPECT_EQ(RootEntries(), std::vector<std::string>{"run"});
}

TEST_F(RunDirectoryTest, CommitRefusesIfDirectoryFilledMeanwhile) {
  const fs::path final_path = root_ / "run";
  RunDirectory run = RunDirectory::Create(final_path.string(), false);
  fs::create_directories(final_path);
  WriteText(final_path / "other.txt", "other");
  EXPECT_THROW(run.Commit(), InputError);
  EXPECT_EQ(ReadAll(final_path / "other.txt"), "other");
  EXPECT_FALSE(run.committed());
}

TEST_F(RunDirectoryTest, DestructionWithoutCommitRemovesStaging) {
  const fs::path final_path = root_ / "run";
  std::string staging;
  {
    RunDirectory run = RunDirectory::Create(final_path.string(), false);
    staging = run.staging_path();
    run.WriteFile("partial.json", "{");
    EXPECT_TRUE(fs::exists(staging));
  }
  EXPECT_FALSE(fs::exists(staging));
  EXPECT_FALSE(fs::exists(final_path));
  EXPECT_TRUE(RootEntries().empty());
}

TEST_F(RunDirectoryTest, DestructionDuringExceptionLeavesNoFinalDirectory) {
  const fs::path final_path = root_ / "run";
  try {
    RunDirectory run = RunDirectory::Create(final_path.string(), false);
    run.WriteFile("half.csv", "1,2\n");
    throw std::runtime_error("calibration failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_FALSE(fs::exists(final_path));
  EXPECT_TRUE(RootEntries().empty());
}

TEST_F(RunDirectoryTest, CreatesParentDirectories) {
  const fs::path final_path = root_ / "a" / "b" / "run";
  RunDirectory run = RunDirectory::Create(final_path.string(), false);
  EXPECT_TRUE(fs::is_directory(root_ / "a" / "b"));
  run.WriteFile("f", "1");
  run.Commit();
  EXPECT_EQ(ReadAll(final_path / "f"), "1");
}

TEST_F(RunDirectoryTest, ParentsItCreatedGoWhenTheRunIsNotCommitted) {
  fs::create_directories(root_ / "kept");
  {
    RunDirectory run = RunDirectory::Create((root_ / "kept" / "new1" / "new2" / "run").string(),
                                            false);
    EXPECT_TRUE(fs::is_directory(root_ / "kept" / "new1" / "new2"));
  }  // a command that failed after creating its output directory
  EXPECT_TRUE(fs::is_directory(root_ / "kept"));  // existed before: kept
  EXPECT_FALSE(fs::exists(root_ / "kept" / "new1"));
  // Kept when the run is committed as failed (the failed directory lives inside them).
  RunDirectory failed = RunDirectory::Create((root_ / "f1" / "run").string(), false);
  const std::string kept = failed.CommitAsFailed("boom");
  EXPECT_TRUE(fs::is_directory(kept));
}

TEST_F(RunDirectoryTest, AnAncestorThatIsAFileIsAnInputErrorNamingIt) {
  WriteText(root_ / "afile", "x");
  try {
    RunDirectory::Create((root_ / "afile" / "sub" / "run").string(), false);
    FAIL() << "created a directory under a file";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (root_ / "afile" / "sub" / "run").string());
    EXPECT_NE(e.message().find("'" + (root_ / "afile").string() + "' is not a directory"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(RootEntries(), std::vector<std::string>{"afile"});
}

TEST_F(RunDirectoryTest, OutputFilesAreCheckedFirstAndWrittenWhole) {
  const fs::path out = root_ / "out.csv";
  CheckOutputFile(out.string(), false);  // a new file in an existing directory
  WriteOutputFile(out.string(), "a,b\n");
  EXPECT_EQ(ReadAll(out), "a,b\n");
  EXPECT_THROW(CheckOutputFile(out.string(), false), InputError);  // exists
  CheckOutputFile(out.string(), true);
  EXPECT_THROW(CheckOutputFile(out.string(), true, out.string()), InputError);  // is the input
  const auto expect_refused = [&](const fs::path& path, const std::string& fragment) {
    try {
      CheckOutputFile(path.string(), true);
      ADD_FAILURE() << path;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), path.string());
      EXPECT_NE(e.message().find(fragment), std::string::npos) << e.what();
    }
    EXPECT_THROW(WriteOutputFile(path.string(), "x"), InputError) << path;
  };
  expect_refused(root_, "is a directory");
  expect_refused(out / "x.csv", "is not a directory");
  expect_refused(root_ / "missing" / "deeper" / "x.csv", "does not exist");
  // Nothing was left behind: no temporaries, no directories.
  EXPECT_EQ(RootEntries(), std::vector<std::string>{"out.csv"});
}

TEST_F(RunDirectoryTest, TrailingSlashNamesTheSameDirectory) {
  RunDirectory run = RunDirectory::Create((root_ / "run").string() + "/", false);
  EXPECT_EQ(run.final_path(), (root_ / "run").string());
  run.Commit();
  EXPECT_EQ(RootEntries(), std::vector<std::string>{"run"});
}

TEST_F(RunDirectoryTest, StagingNamesAreDistinctAndMoveTransfersOwnership) {
  const fs::path final_path = root_ / "run";
  RunDirectory first = RunDirectory::Create((root_ / "other").string(), false);
  RunDirectory second = RunDirectory::Create(final_path.string(), false);
  EXPECT_NE(first.staging_path(), second.staging_path());
  const std::string first_staging = first.staging_path();
  const std::string second_staging = second.staging_path();
  RunDirectory moved(std::move(first));
  EXPECT_EQ(moved.staging_path(), first_staging);
  EXPECT_TRUE(fs::exists(first_staging));
  moved = std::move(second);  // discards moved's original staging directory
  EXPECT_FALSE(fs::exists(first_staging));
  EXPECT_TRUE(fs::exists(second_staging));
  moved.WriteFile("x", "y");
  moved.Commit();
  EXPECT_EQ(ReadAll(final_path / "x"), "y");
  EXPECT_EQ(RootEntries(), std::vector<std::string>{"run"});  // both locks released
}

TEST_F(RunDirectoryTest, APathBeingWrittenIsClaimedAndStaleClaimsAreCleared) {
  const fs::path final_path = root_ / "run";
  {
    RunDirectory first = RunDirectory::Create(final_path.string(), false);
    EXPECT_TRUE(fs::exists(root_ / "run.lock"));
    try {
      RunDirectory::Create(final_path.string(), true);
      FAIL() << "a second writer was let in";
    } catch (const InputError& e) {
      EXPECT_NE(e.message().find("is already writing this output directory"), std::string::npos)
          << e.what();
    }
  }
  EXPECT_TRUE(RootEntries().empty());
  // What a run killed by SIGKILL leaves: its lock and its staging directory. Issue 30: in a
  // container the next run may get the dead run's process id, so the lock file names this very
  // process (`sh -c 'echo $$ > X.lock; exec idcal run ...'` was refused as "already writing");
  // without a flock on it, it is stale whatever pid it holds.
  const std::string pid = std::to_string(::getpid());
  WriteText(root_ / "run.lock", pid);
  fs::create_directories(root_ / ("run.tmp-" + pid + "-7") / "sub");
  fs::create_directories(root_ / ("run.tmp-99999999-0") / "sub");
  fs::create_directories(root_ / ("run.tmp-" + pid + "x"));  // not a staging directory's name
  RunDirectory again = RunDirectory::Create(final_path.string(), false);
  again.Commit();
  EXPECT_EQ(RootEntries(), (std::vector<std::string>{"run", "run.tmp-" + pid + "x"}));
}

TEST_F(RunDirectoryTest, WriteFailureThrowsAnIoErrorWithTheSystemsReason) {
  RunDirectory run = RunDirectory::Create((root_ / "run").string(), false);
  fs::create_directories(run.Path("blocked.txt"));  // a directory where the file should go
  try {
    run.WriteFile("blocked.txt", "x");
    ADD_FAILURE() << "no IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("blocked.txt': Is a directory"), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(run.Path("blocked.txt.part")));
}

// A write the system refuses part-way (a file-size limit stands for a full disk: the write fails
// after the first bytes): both writers throw IoError with the system's reason and leave nothing.
TEST_F(RunDirectoryTest, AWriteTheSystemRefusesIsAnIoErrorAndLeavesNothing) {
  const std::string big(1 << 20, 'x');
  const auto with_size_limit = [](const std::function<void()>& write) {
    struct rlimit old {};
    ::getrlimit(RLIMIT_FSIZE, &old);
    struct rlimit small = old;
    small.rlim_cur = 4096;
    void (*previous)(int) = ::signal(SIGXFSZ, SIG_IGN);
    ::setrlimit(RLIMIT_FSIZE, &small);
    std::string what;
    try {
      write();
    } catch (const IoError& e) {
      what = e.what();
    }
    ::setrlimit(RLIMIT_FSIZE, &old);
    ::signal(SIGXFSZ, previous);
    return what;
  };
  RunDirectory run = RunDirectory::Create((root_ / "run").string(), false);
  EXPECT_NE(with_size_limit([&] { run.WriteFile("big.txt", big); }).find("File too large"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(run.Path("big.txt")));
  EXPECT_FALSE(fs::exists(run.Path("big.txt.part")));
  const std::string out = (root_ / "out.csv").string();
  EXPECT_NE(with_size_limit([&] { WriteOutputFile(out, big); })
                .find("cannot write '" + out + "': File too large"),
            std::string::npos);
  for (const std::string& entry : RootEntries()) {
    EXPECT_EQ(entry.rfind("out.csv", 0), std::string::npos) << entry;  // no staging file left
  }
  EXPECT_EQ(IoError("out/x", "write", ENOSPC).what(),
            std::string("cannot write 'out/x': No space left on device"));
}

}  // namespace
}  // namespace idcal

namespace idcal {
namespace {

TEST(RunDirectoryFailed, PartialOutputIsKeptUnderAFailedName) {
  const std::filesystem::path base =
      std::filesystem::temp_directory_path() / ("idcal_failed_" + std::to_string(::getpid()));
  std::filesystem::remove_all(base);
  const std::string final_path = (base / "run").string();
  RunDirectory run = RunDirectory::Create(final_path, false);
  run.WriteFile("metrics_partial.json", "{}");
  const std::string failed = run.CommitAsFailed("learner crashed");
  ASSERT_FALSE(failed.empty());
  EXPECT_FALSE(std::filesystem::exists(final_path));  // never looks complete
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(failed) / "FAILED.txt"));
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(failed) / "metrics_partial.json"));
  EXPECT_NE(failed.find(".failed-"), std::string::npos);
  EXPECT_EQ(run.CommitAsFailed("again"), "");
  std::filesystem::remove_all(base);
}

}  // namespace
}  // namespace idcal
