// A JSON parameter file sets parameters and choices by name; every bad file throws InputError whose
// message names the file and the problem.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "models/registry.h"
#include "nsprc/io/parameter_file.h"
#include "nsprc/model/errors.h"

namespace nsprc {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

class ParameterFileTest : public ::testing::Test {
 protected:
  ParameterFileTest() : model_(MakeBuiltinModel("sns-hip")) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::path(::testing::TempDir()) /
           ("nsprc_parameter_file_" + std::string(info->name()) + "_" + std::to_string(getpid()));
    std::filesystem::create_directories(dir_);
  }
  ~ParameterFileTest() override { std::filesystem::remove_all(dir_); }

  std::filesystem::path Write(const std::string& name, const std::string& content) {
    const auto path = dir_ / name;
    std::ofstream(path) << content;
    return path;
  }

  // Applies the file, expects an InputError and returns its message.
  std::string ErrorFor(const std::filesystem::path& path) {
    try {
      ApplyParameterFile(*model_, path);
    } catch (const InputError& e) {
      return e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "expected InputError, got another exception: " << e.what();
      return "";
    }
    ADD_FAILURE() << "expected InputError for " << path << ", nothing was thrown";
    return "";
  }

  std::unique_ptr<HybridModel> model_;
  std::filesystem::path dir_;
};

TEST_F(ParameterFileTest, SetsNumbersAndChoices) {
  ApplyParameterFile(*model_, Write("ok.json", R"({"gfb": 0.2, "L": 5e-4, "I_app": 1,
                                                   "friction": "omega"})"));
  EXPECT_EQ(model_->parameter("gfb"), 0.2);
  EXPECT_EQ(model_->parameter("L"), 5e-4);
  EXPECT_EQ(model_->parameter("I_app"), 1.0);  // a JSON integer is a number too
  EXPECT_EQ(model_->choice("friction"), "omega");
  EXPECT_EQ(model_->parameter("Kv"), 5.7886);  // not in the file: unchanged
}

TEST_F(ParameterFileTest, EmptyObjectChangesNothing) {
  ApplyParameterFile(*model_, Write("empty.json", "{}"));
  EXPECT_EQ(model_->parameter("gfb"), 0.1);
}

TEST_F(ParameterFileTest, MissingFile) {
  const auto path = dir_ / "missing.json";
  EXPECT_THAT(ErrorFor(path), AllOf(HasSubstr(path.string()), HasSubstr("cannot be read")));
}

TEST_F(ParameterFileTest, MalformedJson) {
  const auto path = Write("bad.json", R"({"gfb": 0.2,)");
  EXPECT_THAT(ErrorFor(path), AllOf(HasSubstr(path.string()), HasSubstr("not valid JSON")));
  const auto empty = Write("empty.json", "");
  EXPECT_THAT(ErrorFor(empty), AllOf(HasSubstr(empty.string()), HasSubstr("not valid JSON")));
}

// A key given twice would take its last value silently.
TEST_F(ParameterFileTest, AKeyGivenTwiceIsRefused) {
  const auto path = Write("twice.json", R"({"gfb": 0.2, "gfb": 0.3})");
  EXPECT_THAT(ErrorFor(path), AllOf(HasSubstr(path.string()),
                                    HasSubstr("the key \"gfb\" is given twice in one object")));
}

TEST_F(ParameterFileTest, NotAnObject) {
  const auto path = Write("array.json", "[0.1, 0.2]");
  EXPECT_THAT(ErrorFor(path), AllOf(HasSubstr(path.string()), HasSubstr("JSON object")));
}

TEST_F(ParameterFileTest, WrongValueType) {
  for (const std::string value : {"true", "null", "[0.2]", R"({"value": 0.2})"}) {
    const auto path = Write("type.json", R"({"gfb": )" + value + "}");
    EXPECT_THAT(ErrorFor(path),
                AllOf(HasSubstr(path.string()), HasSubstr("'gfb'"), HasSubstr("must be a number")))
        << "value " << value;
  }
  EXPECT_EQ(model_->parameter("gfb"), 0.1);
}

TEST_F(ParameterFileTest, UnknownName) {
  const auto path = Write("unknown.json", R"({"nope": 1})");
  EXPECT_THAT(ErrorFor(path), AllOf(HasSubstr(path.string()), HasSubstr("'nope'")));
}

TEST_F(ParameterFileTest, BadChoiceValue) {
  const auto path = Write("choice.json", R"({"friction": "foo"})");
  EXPECT_THAT(ErrorFor(path),
              AllOf(HasSubstr(path.string()), HasSubstr("'foo'"), HasSubstr("theta|omega")));
}

TEST_F(ParameterFileTest, DomainViolation) {
  const auto negative = Write("negative.json", R"({"L": -1})");
  EXPECT_THAT(ErrorFor(negative),
              AllOf(HasSubstr(negative.string()), HasSubstr("'L'"), HasSubstr("positive")));
  const auto huge_negative = Write("huge_negative.json", R"({"gfb": -1e300})");
  EXPECT_THAT(ErrorFor(huge_negative),
              AllOf(HasSubstr(huge_negative.string()), HasSubstr("'gfb'"), HasSubstr("non-negative")));
  EXPECT_EQ(model_->parameter("L"), 0.000463);
}

// nlohmann::json throws out_of_range (not parse_error) for a number beyond the double range: it
// must still come back as bad input naming the file.
TEST_F(ParameterFileTest, NumberBeyondDoubleRange) {
  const auto path = Write("huge.json", R"({"gfb": 1e400})");
  EXPECT_THAT(ErrorFor(path), AllOf(HasSubstr(path.string()), HasSubstr("1e400")));
}

}  // namespace
}  // namespace nsprc
