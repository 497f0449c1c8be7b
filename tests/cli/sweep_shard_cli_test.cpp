// Sweeps on several machines, run as a user would: three shards merged are the single run (every
// file, provenance and timings aside), rerun repeats a shard and a merged sweep, and the merge
// refuses missing, repeated, foreign and unfinished shards, naming them (exit 2, nothing written).

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/cli_runner.h"
#include "cli/same_files.h"

namespace nsprc::cli_test {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;
using Json = nlohmann::json;


int FileCount(const std::filesystem::path& dir) {
  int files = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    files += entry.is_regular_file();
  }
  return files;
}

class SweepShardCliTest : public CliTest {
 protected:
  SweepShardCliTest() { std::ofstream(dir_ / "w1.json") << R"({"w": 1})"; }
  // 5 x 2 points, two without a cycle (w = b); the model's own w = b (from a parameter file: a
  // swept parameter may not be --set) has none either, so that rhythms are compared with the
  // first ok point, which no shard but the second holds.
  std::string Grid() const {
    return "sweep stuart-landau --params " + Quoted("w1.json") +
           " --param w=1:3:5 --param b=1:1.5:2";
  }
  std::string Sweep() const { return Grid() + " --phases 8"; }
  CliRun Run(const std::string& arguments, const std::string& out) const {
    return RunCli(arguments + " --out " + Quoted(out));
  }
  // The whole sweep into whole/, and shard K of 3 into shard-K/.
  void RunWholeAndShards() { RunWholeAndShards(Sweep()); }
  void RunWholeAndShards(const std::string& sweep) {
    const CliRun whole = Run(sweep, "whole");
    ASSERT_EQ(whole.exit_code, 0) << whole.output;
    for (const char* k : {"1", "2", "3"}) {
      const CliRun shard = Run(sweep + " --shard " + k + "/3", std::string("shard-") + k);
      ASSERT_EQ(shard.exit_code, 0) << shard.output;
    }
  }
  // Merges the three shards into merged/: the same files as whole/, and no others (no
  // shard.csv), byte for byte but for provenance and timings. Returns the merge's report.
  std::string ExpectMergedShardsAreTheSingleRun() {
    const CliRun merge = RunCli("sweep-merge" + Folders({"shard-3", "shard-1", "shard-2"}) +
                                " --out " + Quoted("merged"));
    EXPECT_EQ(merge.exit_code, 0) << merge.output;
    EXPECT_THAT(merge.output, HasSubstr("points), merged from 3 shards"));
    EXPECT_EQ(ExpectSameFiles(dir_ / "whole", dir_ / "merged"),
              FileCount(dir_ / "whole") - std::filesystem::exists(dir_ / "whole" / "sweep.png"));
    EXPECT_EQ(FileCount(dir_ / "merged"), FileCount(dir_ / "whole"));
    return merge.output;
  }
  std::string Folders(std::initializer_list<const char*> names) const {
    std::string text;
    for (const char* name : names) {
      text += ' ';  // appended apart: GCC 12 warns falsely (-Wrestrict) on " " + string
      text += Quoted(name);
    }
    return text;
  }
  void ExpectMergeRefused(const std::string& folders, const std::string& problem) {
    ExpectBadInput("sweep-merge" + folders + " --out " + Quoted("out"), problem);
  }
};

TEST_F(SweepShardCliTest, ThreeShardsMergedAreTheSingleRun) {
  RunWholeAndShards();
  const Json shard = Json::parse(ReadFile(dir_ / "shard-2" / "summary.json"));
  EXPECT_EQ(shard.at("shard").at("index"), 2);
  EXPECT_EQ(shard.at("shard").at("count"), 3);
  EXPECT_EQ(shard.at("shard").at("points"), 3);  // 1, 4, 7
  EXPECT_EQ(shard.at("options").at("shard"), "2/3");
  EXPECT_EQ(shard.at("status_counts").at("ok"), 3);
  EXPECT_THAT(ReadFile(dir_ / "shard-2" / "sweep.csv"), HasSubstr("\n7,2.5,1.5,ok,"));
  EXPECT_TRUE(std::filesystem::exists(dir_ / "shard-2" / "iprc" / "point_0007.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "shard-2" / "iprc" / "point_0006.csv"));

  EXPECT_THAT(ExpectMergedShardsAreTheSingleRun(),
              AllOf(HasSubstr("(10 points), merged from 3 shards"), HasSubstr("8 ok"),
                    HasSubstr("2 no_oscillation")));
  const Json merged = Json::parse(ReadFile(dir_ / "merged" / "summary.json"));
  EXPECT_THAT(merged.at("provenance").at("command").get<std::string>(), HasSubstr("sweep-merge"));
  EXPECT_EQ(merged.at("reference").at("point"), 1);
  EXPECT_FALSE(merged.contains("shard"));
  EXPECT_EQ(merged.at("options").at("shard"), "");

  // A shard repeats itself, the merged sweep the whole one.
  ASSERT_EQ(Run("rerun " + Quoted("shard-2/summary.json"), "shard-2-again").exit_code, 0);
  ExpectSameFiles(dir_ / "shard-2", dir_ / "shard-2-again");
  ASSERT_EQ(Run("rerun " + Quoted("merged/summary.json"), "whole-again").exit_code, 0);
  ExpectSameFiles(dir_ / "whole", dir_ / "whole-again");
}

// gfb = 0.3 has no cycle but a rhythm seen in simulation, which the merged summary counts and
// the plot draws as the single run's do.
TEST_F(SweepShardCliTest, SnsHipRhythmsSeenInSimulationAreMergedAsTheSingleRun) {
  RunWholeAndShards("sweep sns-hip --param gfb=0.1,0.25,0.3 --phases 20");
  ExpectMergedShardsAreTheSingleRun();
  const Json merged = Json::parse(ReadFile(dir_ / "merged" / "summary.json"));
  EXPECT_EQ(merged.at("status_counts").at("observed_rhythm"), 1);
  EXPECT_THAT(ReadFile(dir_ / "merged" / "sweep.gp"), HasSubstr("title 'simulated'"));
}

TEST_F(SweepShardCliTest, MissingRepeatedAndForeignShardsAreNamed) {
  RunWholeAndShards();
  ExpectMergeRefused(Folders({"shard-1", "shard-3"}),
                     "missing shard 2/3 (3 of the 10 points: 1, 4, 7): none of the folders given "
                     "holds it");
  ExpectMergeRefused(Folders({"shard-1"}), "missing shards 2/3 and 3/3 (6 of the 10 points:");
  ExpectMergeRefused(Folders({"shard-1", "shard-2", "shard-3", "shard-2"}),
                     "shard 2/3 is given twice: ");
  ExpectMergeRefused(Folders({"whole"}), "holds a sweep run whole, not a shard");
  ExpectMergeRefused(Folders({"nothing"}), "is not a folder");
  // Into one of the shards' own folders: it would be replaced by the merge, and gone.
  ExpectBadInput("sweep-merge" + Folders({"shard-1", "shard-2", "shard-3"}) + " --out " +
                     Quoted("shard-1/"),
                 "is one of the shards' folders: the merged sweep would replace it");
  EXPECT_TRUE(std::filesystem::exists(dir_ / "shard-1" / "shard.csv"));

  ASSERT_EQ(Run(Grid() + " --phases 9 --shard 2/3", "other").exit_code, 0);
  ExpectMergeRefused(Folders({"shard-1", "other", "shard-3"}),
                     "are shards of different sweeps: option 'phases' is 9 in ");
  ASSERT_EQ(Run(Sweep() + " --shard 2/4", "quarter").exit_code, 0);
  ExpectMergeRefused(Folders({"shard-1", "quarter", "shard-3"}), "number of shards is 4 in ");

  // A shard that did not finish, and one whose iPRC file went missing.
  std::filesystem::copy(dir_ / "shard-2", dir_ / "stopped", std::filesystem::copy_options::recursive);
  Json summary = Json::parse(ReadFile(dir_ / "stopped" / "summary.json"));
  summary["status"] = "interrupted";
  std::ofstream(dir_ / "stopped" / "summary.json") << summary.dump(2);
  ExpectMergeRefused(Folders({"shard-1", "stopped", "shard-3"}),
                     "(shard 2/3) did not complete: its status is 'interrupted'");
  std::filesystem::remove(dir_ / "shard-2" / "iprc" / "point_0004.csv");
  ExpectMergeRefused(Folders({"shard-1", "shard-2", "shard-3"}),
                     "(shard 2/3): point 4 is ok but its iprc/point_0004.csv is missing");

  // An iPRC file cut short (a copy interrupted), and a point moved off the grid (an edited table),
  // with the other shards whole again.
  std::filesystem::copy(dir_ / "whole" / "iprc" / "point_0004.csv",
                        dir_ / "shard-2" / "iprc" / "point_0004.csv");
  std::filesystem::copy(dir_ / "shard-1", dir_ / "cut", std::filesystem::copy_options::recursive);
  const std::filesystem::path iprc = dir_ / "cut" / "iprc" / "point_0006.csv";
  const std::string whole = ReadFile(iprc);
  std::ofstream(iprc) << whole.substr(0, whole.size() / 2);  // within a line
  ExpectMergeRefused(Folders({"cut", "shard-2", "shard-3"}), "its iprc/point_0006.csv, line ");
  std::ofstream(iprc) << whole.substr(0, whole.rfind('\n', whole.size() / 2) + 1);  // at one
  ExpectMergeRefused(Folders({"cut", "shard-2", "shard-3"}),
                     "its iprc/point_0006.csv: its samples end at t = ");
  std::filesystem::copy(dir_ / "shard-1", dir_ / "moved", std::filesystem::copy_options::recursive);
  std::string table = ReadFile(dir_ / "moved" / "sweep.csv");
  const std::string on_grid = "\n6,2.5,1,ok,";
  ASSERT_NE(table.find(on_grid), std::string::npos) << table;
  table.replace(table.find(on_grid), on_grid.size(), "\n6,2.5,1.25,ok,");
  std::ofstream(dir_ / "moved" / "sweep.csv") << table;
  ExpectMergeRefused(Folders({"moved", "shard-2", "shard-3"}),
                     "sweep.csv, line 4, column b: '1.25' is not the grid's b at point 6 (1)");
}

// Shards are told apart by what their model file computes, not by its path: the same file at two
// paths merges; an edited one (its equations, not only its defaults) does not, nor reruns.
TEST_F(SweepShardCliTest, ShardsOfAnEditedModelFileAreRefused) {
  const std::string lif =
      "format = \"nsprc-model 1\"\nname = \"lif\"\nt_end = 10\n"
      "state = [{ name = \"v\", init = 0 }]\n[parameters]\nI = 1.5\n"
      "[dynamics]\nequations = \"v' = I - v\"\n"
      "[[resets]]\nname = \"spike\"\nguard = \"v - 1\"\ndirection = \"rising\"\n"
      "set = \"v = 0\"\n[phase]\nreset = \"spike\"\n";
  for (const char* folder : {"a", "b", "c"}) std::filesystem::create_directories(dir_ / folder);
  std::ofstream(dir_ / "a" / "lif.toml") << lif;
  std::ofstream(dir_ / "b" / "lif.toml") << "# the same model, commented\n" << lif;
  std::string edited = lif;
  edited.replace(edited.find("I - v"), 5, "I - v + 0.01");
  std::ofstream(dir_ / "c" / "lif.toml") << edited;
  const auto shard = [&](const char* folder, const char* k) {
    const CliRun run = Run("sweep " + Quoted(std::string(folder) + "/lif.toml") +
                               " --param I=1.2:2:4 --phases 4 --shard " + k + "/2",
                           std::string("lif-") + folder + "-" + k);
    ASSERT_EQ(run.exit_code, 0) << run.output;
  };
  shard("a", "1");
  shard("b", "2");
  shard("c", "2");
  const CliRun merge = RunCli("sweep-merge" + Folders({"lif-a-1", "lif-b-2"}) + " --out " +
                              Quoted("lif-merged"));
  EXPECT_EQ(merge.exit_code, 0) << merge.output;
  ExpectMergeRefused(Folders({"lif-a-1", "lif-c-2"}),
                     "are shards of different sweeps: the model's definition (digest) is ");
  std::ofstream(dir_ / "a" / "lif.toml") << edited;
  ExpectBadInput("rerun " + Quoted("lif-a-1/summary.json") + " --out " + Quoted("out"),
                 "has changed since this run (its definition's digest was ");
}

TEST_F(SweepShardCliTest, BadShardsAreNamed) {
  const std::string sweep = "sweep stuart-landau --param w=2:3:4 --out " + Quoted("out");
  ExpectBadInput(sweep + " --shard 0/3", "--shard '0/3': K must be from 1 to N = 3");
  ExpectBadInput(sweep + " --shard 4/3", "--shard '4/3': K must be from 1 to N = 3");
  ExpectBadInput(sweep + " --shard a/b", "--shard 'a/b': expected K/N");
  ExpectBadInput(sweep + " --shard 1/5", "the grid has 4 points, fewer than its 5 shards");
  // An empty value (an unset shell variable) is not the whole grid.
  ExpectBadInput(sweep + " --shard ''", "--shard: an empty value");
  const CliRun run = RunCli("sweep-merge " + Quoted("x"));
  EXPECT_EQ(run.exit_code, kExitBadInput) << run.output;
  EXPECT_THAT(run.output, AllOf(HasSubstr("--out is required"), Not(HasSubstr("internal"))));
}

}  // namespace
}  // namespace nsprc::cli_test
