// Networks on the command line: check prints the instances and terms, every analysis reads a
// network file, coupling writes its files and refuses a single model, rerun reads the network
// again. And inputs that must never hang or destroy anything: a pipe for a file, an output
// folder of the user's own files.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <fstream>
#include <string>

#include "cli/cli_runner.h"

namespace nsprc {
namespace {

using namespace cli_test;
using ::testing::HasSubstr;
using ::testing::AllOf;

const char* kPair =
    "format = \"nsprc-network 1\"\nname = \"pair\"\n"
    "[instances.a]\nmodel = \"stuart-landau\"\n"
    "[instances.b]\nmodel = \"stuart-landau\"\ninit = { x = -0.5 }\n"
    "[parameters]\nk = 0.05\n"
    "[[coupling]]\nname = \"a_to_b\"\ntarget = \"b.x\"\nterm = \"k*(a.x - b.x)\"\n"
    "[[coupling]]\nname = \"b_to_a\"\ntarget = \"a.x\"\nterm = \"k*(b.x - a.x)\"\n";

class NetworkCliTest : public CliTest {
 protected:
  NetworkCliTest() { std::ofstream(dir_ / "pair.toml") << kPair; }
};

TEST_F(NetworkCliTest, CheckPrintsInstancesAndCouplingTerms) {
  const CliRun run = RunCli("check " + Quoted("pair.toml"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("  b.x [1] = -0.5"));
  EXPECT_THAT(run.output, HasSubstr("  coupling_scale = 1 [1]"));
  EXPECT_THAT(run.output, HasSubstr("coupling terms (2):\n  a_to_b: a -> b.x"));
  EXPECT_THAT(run.output, HasSubstr("is a valid network file"));
}

TEST_F(NetworkCliTest, CouplingWritesItsFilesAndRerunsTheSame) {
  const CliRun run = RunCli("coupling " + Quoted("pair.toml") + " --lags 16 --set k=0.02 --out " +
                            Quoted("out"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("b relative to a: 2 locked lags: 0 (stable"));
  const std::string csv = ReadFile(dir_ / "out" / "coupling.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "psi,H_a_to_b,H_b_to_a,drift_b-a");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 17);
  EXPECT_THAT(ReadFile(dir_ / "out" / "locks.csv"), HasSubstr("b-a,0,"));
  const std::string summary = ReadFile(dir_ / "out" / "summary.json");
  EXPECT_THAT(summary, HasSubstr("\"result\": \"coupling\""));
  EXPECT_THAT(summary, HasSubstr("\"k\": {\n      \"value\": 0.02"));
  const CliRun again = RunCli("rerun " + Quoted("out/summary.json") + " --out " + Quoted("again"));
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(ReadFile(dir_ / "again" / "coupling.csv"), csv);
}

TEST_F(NetworkCliTest, TheCheckRunsAtTheStrengthsGivenAndRerunsAtThem) {
  const CliRun run = RunCli("coupling " + Quoted("pair.toml") +
                            " --lags 16 --set k=0.02 --check --check-strength 0.5 "
                            "--check-strength 0.125 --out " + Quoted("out"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string checks = ReadFile(dir_ / "out" / "checks.csv");
  EXPECT_THAT(checks, HasSubstr("\n1,0.5,b-a,"));
  EXPECT_THAT(checks, HasSubstr("\n1,0.125,b-a,"));
  EXPECT_EQ(std::count(checks.begin(), checks.end(), '\n'), 3);  // header, one stable lock twice
  EXPECT_THAT(ReadFile(dir_ / "out" / "summary.json"),
              HasSubstr("\"check_strengths\": [\n      0.5,\n      0.125\n    ]"));
  const CliRun again = RunCli("rerun " + Quoted("out/summary.json") + " --out " + Quoted("again"));
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(ReadFile(dir_ / "again" / "checks.csv"), checks);
}

TEST_F(NetworkCliTest, ACheckStrengthMustBeAPositiveNumber) {
  ExpectBadInput("coupling " + Quoted("pair.toml") + " --check --check-strength 0",
                 "--check-strength must be a positive finite multiple, got 0");
  ExpectBadInput("coupling " + Quoted("pair.toml") + " --check --check-strength half",
                 "--check-strength");
}

// Without --check no strength is run: --check-strength alone used to be silently ignored.
TEST_F(NetworkCliTest, ACheckStrengthNeedsTheCheck) {
  ExpectBadInput("coupling " + Quoted("pair.toml") + " --check-strength 0.5 --out " + Quoted("out"),
                 "--check-strength has no use without --check: add --check, or leave "
                 "--check-strength out");
  EXPECT_FALSE(std::filesystem::exists(dir_ / "out"));
}

TEST_F(NetworkCliTest, AnalysesReadANetworkAndItsDottedNames) {
  const CliRun run = RunCli("iprc " + Quoted("pair.toml") + " --set b.w=2.01 --phases 10 --out " +
                            Quoted("out"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string csv = ReadFile(dir_ / "out" / "iprc.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "t,a.x,a.y,b.x,b.y");
}

// `nsprc coupling` on the pair with a_to_b's term k*(a.x - b.x) replaced by `term`, written to
// `file`, at 16 lags.
CliRun CouplingWithTerm(const std::string& term, const std::filesystem::path& file) {
  std::string text = kPair;
  text.replace(text.find("k*(a.x - b.x)"), 13, term);
  std::ofstream(file) << text;
  return RunCli("coupling " + ShellQuote(file.string()) + " --lags 16 --out " +
                ShellQuote((file.parent_path() / "out").string()));
}

// sqrt(a.x) of a state that goes negative: H is NaN, and the run says so instead of "ok".
TEST_F(NetworkCliTest, ACouplingTermThatIsNotFiniteAlongTheCyclesFails) {
  const CliRun run = CouplingWithTerm("k*sqrt(a.x)", dir_ / "root.toml");
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_THAT(run.output, HasSubstr("coupling term 'a_to_b': H is not finite"));
  EXPECT_THAT(ReadFile(dir_ / "out" / "summary.json"), HasSubstr("interaction_not_finite"));
}

// log(a.x) is NaN wherever a.x < 0: H is NaN at every lag, and gnuplot, which stops at a plot
// with no defined point, used to fail; the plot leaves the column out and says so in its title.
TEST_F(NetworkCliTest, AnHThatIsNotFiniteAtAnyLagIsLeftOutOfThePlot) {
  const CliRun run = CouplingWithTerm("k*log(a.x - 2)", dir_ / "log.toml");
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_THAT(run.output, HasSubstr("H is not finite"));
  EXPECT_THAT(run.output, ::testing::Not(HasSubstr("gnuplot failed")));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "out" / "gnuplot.log"));
  EXPECT_THAT(ReadFile(dir_ / "out" / "coupling.gp"), HasSubstr("not finite at any lag: H\\_a\\_to\\_b"));
}

// A tolerance for a state the network does not have is refused as cycle refuses it: "x" alone
// names no state of the composite, whose states are a.x, a.y, b.x, b.y.
TEST_F(NetworkCliTest, CouplingRefusesAnAtolForNoStateOfTheNetwork) {
  ExpectBadInput("coupling " + Quoted("pair.toml") + " --lags 16 --atol zz=1e-9",
                 "--atol: model 'pair' has no state 'zz'");
  ExpectBadInput("coupling " + Quoted("pair.toml") + " --lags 16 --atol x=1e-9",
                 "has no state 'x' (states: a.x, a.y, b.x, b.y)");
  EXPECT_EQ(RunCli("coupling " + Quoted("pair.toml") + " --lags 16 --atol a.x=1e-9").exit_code, 0);
}

// k / a.x diverges where a.x crosses zero: H is finite on every lag but means nothing.
TEST_F(NetworkCliTest, ACouplingTermSingularOnTheCyclesFails) {
  std::string text = kPair;
  text.replace(text.find("k*(a.x - b.x)"), 13, "k/a.x");
  std::ofstream(dir_ / "singular.toml") << text;
  const CliRun run =
      RunCli("coupling " + Quoted("singular.toml") + " --lags 16 --out " + Quoted("out"));
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_THAT(run.output, HasSubstr("coupling term 'a_to_b': H changes by"));
  EXPECT_THAT(run.output, HasSubstr("singular on the cycles"));
  EXPECT_THAT(ReadFile(dir_ / "out" / "summary.json"), HasSubstr("interaction_unresolved"));
}

// Two identical integrate-and-fire instances in step spike at one instant. CVODES may report one
// of the two equal roots; the other instance's reset must still fire then, and the period stay
// log 3, where the second reset used to be lost for good.
TEST_F(NetworkCliTest, TwoInstancesThatResetAtOneInstantBothReset) {
  std::ofstream(dir_ / "lif.toml")
      << "format = \"nsprc-model 1\"\nname = \"lif\"\nt_end = 10\n"
         "state = [{ name = \"v\", init = 0 }]\n[parameters]\nI = 1.5\n"
         "[dynamics]\nequations = \"v' = I - v\"\n"
         "[[resets]]\nname = \"spike\"\nguard = \"v - 1\"\ndirection = \"rising\"\n"
         "set = \"v = 0\"\n[phase]\nreset = \"spike\"\n";
  std::ofstream(dir_ / "sync.toml")
      << "format = \"nsprc-network 1\"\nname = \"sync\"\n"
         "[instances.a]\nmodel = \"lif.toml\"\n[instances.b]\nmodel = \"lif.toml\"\n"
         "[[coupling]]\nname = \"ab\"\ntarget = \"b.v\"\nterm = \"-0.05*(a.v - b.v)\"\n"
         "[[coupling]]\nname = \"ba\"\ntarget = \"a.v\"\nterm = \"-0.05*(b.v - a.v)\"\n";
  const CliRun run = RunCli("simulate " + Quoted("sync.toml") + " --out " + Quoted("out"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("phase-reference events: 1.09861229"));
  const std::string events = ReadFile(dir_ / "out" / "events.csv");
  const auto count = [&](const std::string& what) {
    size_t n = 0;
    for (size_t at = events.find(what); at != std::string::npos; at = events.find(what, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count(",a.spike,"), 9u);  // every log 3 = 1.0986 up to 10
  EXPECT_EQ(count(",b.spike,"), 9u);

  // Its cycle is the in-phase one, period log 3, with both instances spiking at the section.
  // The predicted start put b at a phase a rounding short of 1, on its guard just before the
  // spike, where it took the far side and never fired: the search returned a cycle of period 1.16
  // with b held above threshold, status ok.
  const CliRun cycle = RunCli("cycle " + Quoted("sync.toml") + " --out " + Quoted("cycle"));
  ASSERT_EQ(cycle.exit_code, 0) << cycle.output;
  EXPECT_THAT(cycle.output, HasSubstr("period: 1.09861229"));
  const std::string cycle_events = ReadFile(dir_ / "cycle" / "events.csv");
  EXPECT_THAT(cycle_events, AllOf(HasSubstr(",a.spike,"), HasSubstr(",b.spike,")));
}

// A third instance that no term touches: the network has no isolated cycle, so every check
// fails, and the run says so (the predictions and the checks' statuses are still written).
TEST_F(NetworkCliTest, ChecksThatFindNoNetworkCycleFailTheRun) {
  std::string text = kPair;
  text.insert(text.find("[parameters]"), "[instances.c]\nmodel = \"stuart-landau\"\n");
  std::ofstream(dir_ / "trio.toml") << text;
  const CliRun run =
      RunCli("coupling " + Quoted("trio.toml") + " --lags 16 --check --out " + Quoted("out"));
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_THAT(run.output, HasSubstr("the check at coupling_scale 1"));
  // Counted from 1, as checks.csv and summary.json count it.
  EXPECT_THAT(run.output, HasSubstr("(configuration 1)"));
  EXPECT_THAT(ReadFile(dir_ / "out" / "summary.json"), HasSubstr("\"configuration\": 1,"));
  EXPECT_THAT(ReadFile(dir_ / "out" / "summary.json"), HasSubstr("check_failed"));
  EXPECT_TRUE(std::filesystem::exists(dir_ / "out" / "checks.csv"));
}

// A network of a later format is still a network: the error names the network format.
TEST_F(NetworkCliTest, ANetworkOfAnotherFormatVersionIsNamedAsANetwork) {
  std::string text = kPair;
  text.replace(text.find("nsprc-network 1"), 15, "nsprc-network 2");
  std::ofstream(dir_ / "later.toml") << text;
  ExpectBadInput("check " + Quoted("later.toml"),
                 "later.toml:1:10: format must be \"nsprc-network 1\", got 'nsprc-network 2'");
}

TEST_F(NetworkCliTest, CouplingRefusesASingleModel) {
  ExpectBadInput("coupling stuart-landau", "coupling reads a network");
}

TEST_F(NetworkCliTest, APipeForAFileIsRefusedNotReadForEver) {
  ASSERT_EQ(mkfifo((dir_ / "pipe").c_str(), 0600), 0);
  ExpectBadInput("cycle stuart-landau --params " + Quoted("pipe"), "is not a regular file");
  ExpectBadInput("cycle " + Quoted("pipe"), "is not a regular file");
}

TEST_F(NetworkCliTest, AFolderOfTheUsersFilesIsNeverReplaced) {
  std::filesystem::create_directories(dir_ / "project");
  std::ofstream(dir_ / "project" / "notes.txt") << "mine\n";
  const CliRun run = RunCli("cycle stuart-landau --out " + Quoted("project"));
  EXPECT_EQ(run.exit_code, kExitBadInput);
  EXPECT_THAT(run.output, HasSubstr("holds files that are not an nsprc run's"));
  EXPECT_EQ(ReadFile(dir_ / "project" / "notes.txt"), "mine\n");
}

}  // namespace
}  // namespace nsprc
