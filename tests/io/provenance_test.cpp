// The command recorded in a run's provenance reads back in a POSIX shell as the words it ran
// with: a line break, a quote or a space in an argument is quoted, a plain argument is not.

#include "nsprc/io/provenance.h"

#include <gtest/gtest.h>

namespace nsprc {
namespace {

TEST(Provenance, TheCommandQuotesWhatAShellWouldSplitOrExpand) {
  const char* const argv[] = {"/usr/bin/nsprc", "cycle",  "sns-hip", "--out", "a b",
                              "it's",           "o\nx",   "",        "x=1.5e-3"};
  const Provenance p = MakeProvenance(9, argv);
  EXPECT_EQ(p.command, "nsprc cycle sns-hip --out 'a b' 'it'\\''s' 'o\nx' '' x=1.5e-3");
  EXPECT_FALSE(p.version.empty());
}

}  // namespace
}  // namespace nsprc
