// The digest that tells runs of one model file from runs of an edited one: comments and docs
// leave it, everything that changes results changes it.

#include "nsprc/model_file/model_digest.h"

#include <gtest/gtest.h>

#include <string>

#include "nsprc/model_file/file_model.h"

namespace nsprc {
namespace {

const std::string kLif =
    "format = \"nsprc-model 1\"\nname = \"lif\"\nt_end = 10\n"
    "state = [{ name = \"v\", init = 0 }]\n[parameters]\nI = 1.5\n"
    "[dynamics]\nequations = \"v' = I - v\"\n"
    "[[resets]]\nname = \"spike\"\nguard = \"v - 1\"\ndirection = \"rising\"\n"
    "set = \"v = 0\"\n[phase]\nreset = \"spike\"\n";

std::string Digest(const std::string& text) {
  return ModelFromText(text, "m.toml")->spec().definition_digest;
}

std::string Replaced(std::string text, const std::string& from, const std::string& to) {
  return text.replace(text.find(from), from.size(), to);
}

TEST(ModelDigest, ChangesWithWhatChangesResultsOnly) {
  const std::string digest = Digest(kLif);
  EXPECT_EQ(digest.size(), 16u);
  EXPECT_EQ(Digest("# a comment\n" + kLif), digest);
  EXPECT_NE(Digest(Replaced(kLif, "I - v", "I - v + 0.01")), digest);
  EXPECT_NE(Digest(Replaced(kLif, "v - 1", "v - 0.9")), digest);
  EXPECT_NE(Digest(Replaced(kLif, "v = 0\"", "v = 0.1\"")), digest);
  // A state's own tolerance and the default run time change results too (they were left out).
  EXPECT_NE(Digest(Replaced(kLif, "init = 0 }", "init = 0, atol = 1e-4 }")), digest);
  EXPECT_NE(Digest(Replaced(kLif, "t_end = 10", "t_end = 0.5")), digest);
}

}  // namespace
}  // namespace nsprc
