// An output folder is written all or nothing: a reader sees one run's files, never a mix, and a
// second run into a folder in use is refused.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <unistd.h>

#include "nsprc/io/atomic_file.h"
#include "nsprc/io/staged_folder.h"
#include "test_util.h"
#include "nsprc/model/errors.h"

namespace nsprc {
namespace {

using ::testing::HasSubstr;

// The head of a summary.json an earlier run wrote.
constexpr const char* kOldSummary = "{\n  \"provenance\": {\n    \"tool\": \"nsprc\",\n";

class StagedFolderTest : public ::testing::Test {
 protected:
  StagedFolderTest() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::path(::testing::TempDir()) /
           ("nsprc_staged_" + std::string(info->name()) + "_" + std::to_string(getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  ~StagedFolderTest() override { std::filesystem::remove_all(dir_); }

  // The names in a folder, hidden ones (the lock) left out.
  static std::set<std::string> Names(const std::filesystem::path& folder) {
    std::set<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(folder)) {
      const std::string name = entry.path().filename().string();
      if (name[0] != '.') names.insert(name);
    }
    return names;
  }
  static std::string Read(const std::filesystem::path& path) {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }

  std::filesystem::path dir_;
};

TEST_F(StagedFolderTest, ANewFolderAppearsWholeOnCommit) {
  const auto target = dir_ / "out";
  {
    StagedFolder folder(target);
    WriteFileAtomically(folder.staging() / "a.csv", "1\n");
    EXPECT_FALSE(std::filesystem::exists(target));  // nothing shows before the commit
    folder.Commit();
  }
  EXPECT_EQ(Names(target), (std::set<std::string>{"a.csv"}));
  EXPECT_EQ(Names(dir_), (std::set<std::string>{"out"}));  // no staging folder left beside it
}

TEST_F(StagedFolderTest, ACommitReplacesTheWholeOldRun) {
  const auto target = dir_ / "out";
  std::filesystem::create_directories(target / "iprc");
  std::ofstream(target / "old.csv") << "old\n";
  std::ofstream(target / "iprc" / "point_0001.csv") << "old\n";
  std::ofstream(target / "summary.json") << kOldSummary;
  {
    StagedFolder folder(target);
    WriteFileAtomically(folder.staging() / "summary.json", "new\n");
    // Until the commit the old run is there, whole.
    EXPECT_EQ(Names(target), (std::set<std::string>{"iprc", "old.csv", "summary.json"}));
    folder.Commit();
  }
  EXPECT_EQ(Names(target), (std::set<std::string>{"summary.json"}));
  EXPECT_EQ(Read(target / "summary.json"), "new\n");
  EXPECT_EQ(Names(dir_), (std::set<std::string>{"out"}));
}

TEST_F(StagedFolderTest, WithoutACommitTheOldRunStays) {
  const auto target = dir_ / "out";
  std::filesystem::create_directories(target);
  std::ofstream(target / "summary.json") << kOldSummary;
  {
    StagedFolder folder(target);
    WriteFileAtomically(folder.staging() / "summary.json", "half\n");
  }  // the run threw before it could commit
  EXPECT_EQ(Read(target / "summary.json"), kOldSummary);
  EXPECT_EQ(Names(dir_), (std::set<std::string>{"out"}));
}

TEST_F(StagedFolderTest, ASecondRunIntoTheSameFolderIsRefused) {
  const auto target = dir_ / "out";
  {
    StagedFolder first(target);
    try {
      StagedFolder second(dir_ / "." / "out");  // the same folder, named another way
      ADD_FAILURE() << "a second run into a folder in use should be refused";
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr("in use by another nsprc run"));
    }
    first.Commit();
  }
  EXPECT_NO_THROW(StagedFolder third(target));  // free again once the first is done
}

TEST_F(StagedFolderTest, ATargetThatIsAFileIsBadInput) {
  std::ofstream(dir_ / "plain") << "x";
  EXPECT_THROW(StagedFolder folder(dir_ / "plain"), InputError);
  EXPECT_EQ(Read(dir_ / "plain"), "x");
}

// A run replaces its folder whole: a folder of the user's own files (no run's summary.json in it,
// "--out ." in a project) is refused before anything is written, and left as it was.
TEST_F(StagedFolderTest, AFolderOfOtherFilesIsBadInputAndKept) {
  const auto target = dir_ / "project";
  std::filesystem::create_directories(target);
  std::ofstream(target / "notes.txt") << "mine\n";
  std::ofstream(target / "summary.json") << "{\"not\": \"a run\"}\n";
  try {
    StagedFolder folder(target);
    ADD_FAILURE() << "a folder of other files should be refused";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("holds files that are not an nsprc run's"));
  }
  EXPECT_EQ(Read(target / "notes.txt"), "mine\n");
  EXPECT_EQ(Names(dir_), (std::set<std::string>{"project"}));
  std::filesystem::create_directories(dir_ / "empty");
  EXPECT_NO_THROW(StagedFolder empty(dir_ / "empty"));  // an empty folder is fine
}

// nsprc bench writes bench.json, not summary.json: its folder is a run's too, and a second bench
// replaces it.
TEST_F(StagedFolderTest, ABenchFolderIsARunsFolder) {
  const auto target = dir_ / "bench";
  std::filesystem::create_directories(target);
  std::ofstream(target / "bench.json") << kOldSummary;
  {
    StagedFolder folder(target);
    WriteFileAtomically(folder.staging() / "bench.json", "new\n");
    folder.Commit();
  }
  EXPECT_EQ(Read(target / "bench.json"), "new\n");
}

// A run's folder with files of the user's added beside its own ("written" in its summary) is
// not replaced: those files would go with it.
TEST_F(StagedFolderTest, ARunsFolderWithTheUsersFilesAddedIsRefused) {
  const std::filesystem::path target = dir_ / "out";
  std::filesystem::create_directories(target / "myplots");
  std::ofstream(target / "summary.json")
      << "{\n  \"provenance\": {\n    \"tool\": \"nsprc\"\n  },\n"
         "  \"written\": [\"iprc.csv\", \"summary.json\"]\n}\n";
  std::ofstream(target / "iprc.csv") << "1\n";
  std::ofstream(target / "notes.txt") << "mine\n";
  EXPECT_THAT(testing::InputErrorMessage([&] { StagedFolder folder(target); }),
              ::testing::HasSubstr("holds files that its nsprc run did not write (myplots, notes.txt)"));
  std::filesystem::remove_all(target / "myplots");
  std::filesystem::remove(target / "notes.txt");
  StagedFolder folder(target);  // its own files only: replaced
  folder.Commit();
}

// A killed run's staging folder (a second signal ends a run before it cleans up) goes with the
// next run into the same target; another target's is left alone.
TEST_F(StagedFolderTest, AKilledRunsStagingFolderIsRemovedByTheNextRun) {
  std::filesystem::create_directories(dir_ / "out.nsprc-running-99999999" / "iprc");
  std::filesystem::create_directories(dir_ / "other.nsprc-running-99999999");
  {
    StagedFolder folder(dir_ / "out");
    folder.Commit();
  }
  EXPECT_FALSE(std::filesystem::exists(dir_ / "out.nsprc-running-99999999"));
  EXPECT_TRUE(std::filesystem::exists(dir_ / "other.nsprc-running-99999999"));
}

}  // namespace
}  // namespace nsprc
