// CSV text is exact (numbers read back bit for bit) and files are written whole or not at all.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <unistd.h>
#include <vector>

#include "nsprc/io/atomic_file.h"
#include "nsprc/io/csv.h"
#include "nsprc/model/errors.h"

namespace nsprc {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

TEST(FormatNumberTest, RoundTripsExactly) {
  const std::vector<double> values = {0.0,
                                      0.1,
                                      1e-300,
                                      -2.5e17,
                                      1.0 / 3.0,
                                      std::numbers::pi,
                                      0.1 + 0.2,
                                      -123456.789,
                                      std::numeric_limits<double>::max(),
                                      std::numeric_limits<double>::min(),
                                      std::numeric_limits<double>::denorm_min()};
  for (const double value : values) {
    const std::string text = FormatNumber(value);
    // Exact equality is the point: the text must read back as the same double.
    EXPECT_EQ(std::strtod(text.c_str(), nullptr), value) << "text '" << text << "'";
  }
  const std::string negative_zero = FormatNumber(-0.0);
  EXPECT_EQ(negative_zero, "-0");
  EXPECT_TRUE(std::signbit(std::strtod(negative_zero.c_str(), nullptr))) << negative_zero;
}

TEST(FormatNumberTest, IsShortest) {
  EXPECT_EQ(FormatNumber(0.1), "0.1");
  EXPECT_EQ(FormatNumber(1e-300), "1e-300");
  EXPECT_EQ(FormatNumber(-2.5e17), "-2.5e+17");
  EXPECT_EQ(FormatNumber(2.0), "2");
  EXPECT_EQ(FormatNumber(0.1 + 0.2), "0.30000000000000004");
}

TEST(FormatNumberTest, NonFiniteText) {
  EXPECT_EQ(FormatNumber(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(FormatNumber(-std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(FormatNumber(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(FormatNumber(-std::numeric_limits<double>::infinity()), "-inf");
}

TEST(CsvTableTest, HeaderAndRows) {
  CsvTable table({"t", "x", "y"});
  EXPECT_EQ(table.columns(), 3u);
  table.AddRow(std::vector<double>{0.0, 0.5, -1e-3});
  table.AddRow(std::vector<std::string>{"a,b", "say \"hi\"", "plain"});
  EXPECT_EQ(table.text(), "t,x,y\n0,0.5,-0.001\n\"a,b\",\"say \"\"hi\"\"\",plain\n");
}

TEST(CsvTableTest, WrongRowWidthThrows) {
  CsvTable table({"t", "x", "y"});
  EXPECT_THROW(table.AddRow(std::vector<double>{1.0, 2.0}), std::logic_error);
  EXPECT_THROW(table.AddRow(std::vector<double>{1.0, 2.0, 3.0, 4.0}), std::logic_error);
  EXPECT_THROW(table.AddRow(std::vector<std::string>{"a", "b", "c", "d"}), std::logic_error);
  // A rejected row leaves no partial line behind.
  EXPECT_EQ(table.text(), "t,x,y\n");
}

// What CsvTable writes, ParseCsv reads back cell for cell: commas, quotes and line breaks in
// cells, empty cells, a last line without its line break.
TEST(CsvTableTest, ParsedBackCellForCell) {
  const std::vector<std::string> header = {"a", "b", "c"};
  const std::vector<std::vector<std::string>> rows = {
      {"x,y", "say \"hi\"", ""}, {"two\nlines", "", "\"\""}, {"", "", ""}};
  CsvTable table(header);
  for (const auto& row : rows) table.AddRow(row);
  CsvRows expected = {header};
  expected.insert(expected.end(), rows.begin(), rows.end());
  EXPECT_EQ(ParseCsv(table.text(), "table"), expected);
  EXPECT_EQ(ParseCsv("a,b\n1,2", "table"), (CsvRows{{"a", "b"}, {"1", "2"}}));
  EXPECT_EQ(ParseCsv("", "table"), CsvRows{});
}

TEST(CsvTableTest, MalformedTextIsNamed) {
  try {
    ParseCsv("a,b\n1,2\n3\n", "'t.csv'");
    ADD_FAILURE() << "a short row was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("'t.csv', line 3: 1 cells where the header has 2"));
  }
  EXPECT_THROW(ParseCsv("a,b\n\"1,2\n", "t"), InputError);  // a quote never closed
}

class AtomicFileTest : public ::testing::Test {
 protected:
  AtomicFileTest() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::path(::testing::TempDir()) /
           ("nsprc_atomic_file_" + std::string(info->name()) + "_" + std::to_string(getpid()));
    std::filesystem::remove_all(dir_);
  }
  ~AtomicFileTest() override { std::filesystem::remove_all(dir_); }

  static std::string Read(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }

  std::filesystem::path dir_;
};

TEST_F(AtomicFileTest, WritesWholeContentAndCreatesParents) {
  const auto path = dir_ / "a" / "b" / "data.csv";
  const std::string content = std::string("t,x\n0,1\n") + '\0' + "binary\r\n" +
                              std::string(100000, 'z');
  WriteFileAtomically(path, content);
  const std::string written = Read(path);
  EXPECT_EQ(written.size(), content.size());
  EXPECT_EQ(written, content);
  // Nothing but the file itself is left in the folder.
  int entries = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(path.parent_path())) {
    ++entries;
  }
  EXPECT_EQ(entries, 1);
}

TEST_F(AtomicFileTest, ReplacesExistingContent) {
  const auto path = dir_ / "summary.json";
  WriteFileAtomically(path, "a long first version\n");
  WriteFileAtomically(path, "short\n");
  EXPECT_EQ(Read(path), "short\n");
  WriteFileAtomically(path, "");
  EXPECT_EQ(Read(path), "");
  // No temporary is left beside it.
  int entries = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir_)) ++entries;
  EXPECT_EQ(entries, 1);
}

TEST_F(AtomicFileTest, AFolderThatCannotBeMadeIsBadInputWithTheSystemsReason) {
  // /proc refuses new entries even to root, so this holds whoever runs the tests.
  const std::filesystem::path path = "/proc/nsprc-no-such-folder/data.csv";
  try {
    WriteFileAtomically(path, "x");
    ADD_FAILURE() << "writing below /proc should throw";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("/proc/nsprc-no-such-folder"), HasSubstr("cannot create")));
  }
}

TEST_F(AtomicFileTest, ParentThatIsAFileIsNamed) {
  WriteFileAtomically(dir_ / "plain", "x");
  const auto path = dir_ / "plain" / "data.csv";
  try {
    WriteFileAtomically(path, "y");
    ADD_FAILURE() << "writing below a regular file should throw";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), HasSubstr((dir_ / "plain").string()));
  }
  EXPECT_EQ(Read(dir_ / "plain"), "x");
}

}  // namespace
}  // namespace nsprc
