// Options listed once: the field list validates, names the option as the front end types it,
// and round-trips through an option list (what summary.json stores and rerun reads back).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

#include "nsprc/model/errors.h"
#include "nsprc/model/option_fields.h"
#include "test_util.h"

namespace nsprc {
namespace {

using ::testing::HasSubstr;
using testing::InputErrorMessage;

struct ExampleOptions {
  int phases = 250;
  double eps = 1e-2;
  bool central = false;
  std::optional<double> event_window;
  std::vector<std::string> params;
  std::string label = "x";

  template <class Self, class Visitor>
  static void Fields(Self& self, Visitor& visit) {
    visit({"phases", "phases", AtLeast(1)}, self.phases);
    visit({"eps", "perturbation", Positive()}, self.eps);
    visit({"central", "central differences"}, self.central);
    visit({.name = "event_window", .doc = "window", .bounds = NonNegative(), .noun = "time"},
          self.event_window);
    visit({.name = "params", .doc = "names", .flag = "--param", .required = true}, self.params);
    visit({"label", "a label"}, self.label);
  }
};

ExampleOptions Valid() {
  ExampleOptions o;
  o.params = {"w"};
  return o;
}

// Restores the library's naming after a test that switches to the command line's.
class OptionFieldsTest : public ::testing::Test {
 protected:
  ~OptionFieldsTest() override { SetOptionNaming(OptionNaming::kPlain); }
};

TEST_F(OptionFieldsTest, BoundsAreCheckedAndNamedAsTyped) {
  EXPECT_NO_THROW(ValidateFields(Valid()));
  ExampleOptions o = Valid();
  o.phases = 0;
  EXPECT_EQ(InputErrorMessage([&] { ValidateFields(o); }), "phases must be at least 1, got 0");
  SetOptionNaming(OptionNaming::kCommandLine);
  EXPECT_EQ(InputErrorMessage([&] { ValidateFields(o); }), "--phases must be at least 1, got 0");
  o = Valid();
  o.eps = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(InputErrorMessage([&] { ValidateFields(o); }),
            "--eps must be a positive finite number, got nan");
  o = Valid();
  o.event_window = -1.0;
  EXPECT_EQ(InputErrorMessage([&] { ValidateFields(o); }),
            "--event-window must be a finite time >= 0, got -1");
  o = Valid();
  o.params.clear();
  EXPECT_EQ(InputErrorMessage([&] { ValidateFields(o); }), "--param is required");
}

TEST_F(OptionFieldsTest, ABoundaryValueIsAccepted) {
  ExampleOptions o = Valid();
  o.phases = 1;
  o.event_window = 0.0;  // closed bound
  EXPECT_NO_THROW(ValidateFields(o));
  o.eps = 0.0;  // open bound
  EXPECT_THAT(InputErrorMessage([&] { ValidateFields(o); }), HasSubstr("eps must be"));
}

TEST_F(OptionFieldsTest, AListRoundTripsEveryField) {
  ExampleOptions given = Valid();
  given.phases = 17;
  given.eps = 3e-4;
  given.central = true;
  given.event_window = 0.25;
  given.params = {"a", "b"};
  given.label = "y";
  const OptionList list = CollectOptions(given);
  ASSERT_EQ(list.size(), 6u);
  EXPECT_EQ(list[0].name, "phases");
  ExampleOptions read;
  ApplyOptions(list, "test", read);
  EXPECT_EQ(read.phases, 17);
  EXPECT_EQ(read.eps, 3e-4);
  EXPECT_TRUE(read.central);
  EXPECT_EQ(read.event_window, 0.25);
  EXPECT_EQ(read.params, given.params);
  EXPECT_EQ(read.label, "y");
  // An unset optional is written as null and read back unset.
  given.event_window.reset();
  read.event_window = 1.0;
  ApplyOptions(CollectOptions(given), "test", read);
  EXPECT_FALSE(read.event_window.has_value());
}

TEST_F(OptionFieldsTest, AnUnknownNameOrAWrongTypeIsNamed) {
  ExampleOptions o;
  EXPECT_EQ(InputErrorMessage([&] { ApplyOptions({{"speed", 2.0}}, "'s.json'", o); }),
            "'s.json': unknown option 'speed'");
  EXPECT_EQ(InputErrorMessage([&] { ApplyOptions({{"phases", std::string("ten")}}, "'s.json'", o); }),
            "'s.json': option 'phases' must be an integer, got a string");
  // A whole number where a double is expected is fine (JSON writes 2.0 as 2).
  ApplyOptions({{"eps", 2L}}, "'s.json'", o);
  EXPECT_EQ(o.eps, 2.0);
}

struct ToleranceOptions {
  NumberByName atol = 1e-10;
  template <class Self, class Visitor>
  static void Fields(Self& self, Visitor& visit) {
    visit({"atol", "tolerance", OpenInterval(0, 1), {}, "VALUE|STATE=VALUE"}, self.atol);
  }
};

// A number for all items is written as a number; with overrides, as the texts a user types, and
// read back either way.
TEST_F(OptionFieldsTest, NumberByNameRoundTripsAsANumberOrTexts) {
  ToleranceOptions given;
  EXPECT_TRUE(std::holds_alternative<double>(CollectOptions(given)[0].value));
  given.atol.all = 1e-12;
  given.atol.by_name = {{"Ca", 1e-16}, {"K", 1e-17}};
  const OptionList list = CollectOptions(given);
  EXPECT_EQ(std::get<std::vector<std::string>>(list[0].value),
            (std::vector<std::string>{"1e-12", "Ca=1e-16", "K=1e-17"}));
  ToleranceOptions read;
  ApplyOptions(list, "test", read);
  EXPECT_EQ(read.atol.all, 1e-12);
  ASSERT_NE(read.atol.Find("Ca"), nullptr);
  EXPECT_EQ(*read.atol.Find("Ca"), 1e-16);
  EXPECT_EQ(*read.atol.Find("K"), 1e-17);
  EXPECT_EQ(read.atol.Find("h"), nullptr);
  // Overrides alone keep the number for all items.
  ToleranceOptions only;
  ReadNumberByName({"atol", "", {}, {}, "VALUE|STATE=VALUE"}, {"h=1e-3"}, only.atol);
  EXPECT_EQ(only.atol.all, 1e-10);
  EXPECT_EQ(*only.atol.Find("h"), 1e-3);
}

TEST_F(OptionFieldsTest, NumberByNameEntriesAreChecked) {
  const Field field{"atol", "", OpenInterval(0, 1), {}, "VALUE|STATE=VALUE"};
  NumberByName value;
  EXPECT_EQ(InputErrorMessage([&] { ReadNumberByName(field, {"h=x"}, value); }),
            "atol expects VALUE|STATE=VALUE, got 'h=x'");
  EXPECT_EQ(InputErrorMessage([&] { ReadNumberByName(field, {"=1"}, value); }),
            "atol expects VALUE|STATE=VALUE, got '=1'");
  ToleranceOptions o;
  o.atol.by_name = {{"h", 2.0}};
  EXPECT_EQ(InputErrorMessage([&] { ValidateFields(o); }),
            "atol 'h' must be a finite number in (0, 1), got 2");
}

// A value given twice would silently take the last one, as a repeated --set would: refused.
TEST_F(OptionFieldsTest, NumberByNameRefusesAValueGivenTwice) {
  const Field field{"atol", "", OpenInterval(0, 1), {}, "VALUE|STATE=VALUE"};
  NumberByName value;
  EXPECT_EQ(InputErrorMessage([&] { ReadNumberByName(field, {"1e-8", "h=1e-3", "1e-6"}, value); }),
            "atol is given twice ('1e-8' and '1e-6'): give it once");
  ToleranceOptions o;
  ReadNumberByName(field, {"h=1e-8", "v=1e-3", "h=1e-6"}, o.atol);
  EXPECT_EQ(InputErrorMessage([&] { ValidateFields(o); }),
            "atol 'h' is given twice (1e-08 and 1e-06): give it once");
  // Through a summary's option list too.
  ToleranceOptions read;
  EXPECT_EQ(InputErrorMessage([&] {
              ApplyOptions({{"atol", std::vector<std::string>{"1e-9", "h=1e-8", "h=1e-7"}}},
                           "test", read);
              ValidateFields(read);
            }),
            "atol 'h' is given twice (1e-08 and 1e-07): give it once");
}

struct CheckOptions {
  bool check = false;
  std::vector<double> strengths = {1.0};
  template <class Self, class Visitor>
  static void Fields(Self& self, Visitor& visit) {
    visit({"check", ""}, self.check);
    visit({.name = "strengths", .doc = "", .bounds = Positive(), .needs = "check"},
          self.strengths);
  }
};

// An option that only has a use with another is refused without it, rather than ignored.
TEST_F(OptionFieldsTest, AFieldGivenWithoutTheFieldItNeedsIsRefused) {
  CheckOptions o;
  ValidateFields(o);
  o.strengths = {0.5};
  EXPECT_EQ(InputErrorMessage([&] { ValidateFields(o); }),
            "strengths has no use without check: add check, or leave strengths out");
  o.check = true;
  ValidateFields(o);
  o.strengths = {1.0};  // the default: nothing given
  o.check = false;
  ValidateFields(o);
}

struct StrengthOptions {
  std::vector<double> strengths = {1.0, 0.5};
  template <class Self, class Visitor>
  static void Fields(Self& self, Visitor& visit) {
    visit({.name = "strengths", .doc = "", .bounds = Positive(), .flag = "--strength"},
          self.strengths);
  }
};

TEST_F(OptionFieldsTest, AListOfNumbersIsCheckedEntryByEntryAndRoundTrips) {
  StrengthOptions o;
  o.strengths = {1.0, -0.5};
  SetOptionNaming(OptionNaming::kCommandLine);
  EXPECT_EQ(InputErrorMessage([&] { ValidateFields(o); }),
            "--strength must be a positive finite number, got -0.5");
  StrengthOptions given, read;
  given.strengths = {0.25, 4.0};
  ApplyOptions(CollectOptions(given), "test", read);
  EXPECT_EQ(read.strengths, given.strengths);
  ApplyOptions({{"strengths", std::vector<std::string>{}}}, "test", read);  // JSON's []
  EXPECT_TRUE(read.strengths.empty());
  EXPECT_EQ(InputErrorMessage([&] {
              ApplyOptions({{"strengths", std::vector<std::string>{"a"}}}, "'s.json'", read);
            }),
            "'s.json': option 'strengths' must be a list of numbers, got a list of strings");
}

}  // namespace
}  // namespace nsprc
