// Parameters and choices are set by name, read back, validated, and change the equations; every bad
// input throws InputError with a message that names it.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <string_view>

#include "models/registry.h"
#include "models/sns_hip/sns_hip.h"
#include "nsprc/model/errors.h"
#include "test_util.h"

namespace nsprc {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using testing::InputErrorMessage;


TEST(ParametersTest, DefaultsComeFromTheSpec) {
  for (const auto& builtin : BuiltinModels()) {
    auto model = MakeBuiltinModel(builtin.name);
    EXPECT_EQ(model->name(), builtin.name);
    for (const auto& p : model->spec().parameters) EXPECT_EQ(model->parameter(p.name), p.value) << p.name;
  }
  auto sns = MakeBuiltinModel("sns-hip");
  EXPECT_EQ(sns->parameter("gfb"), 0.1);
  EXPECT_EQ(sns->parameter("L"), 0.000463);
  EXPECT_EQ(sns->choice("friction"), "theta");
}

TEST(ParametersTest, SetByNameReadsBack) {
  auto model = MakeBuiltinModel("sns-hip");
  model->SetParameter("gfb", 0.25);
  EXPECT_EQ(model->parameter("gfb"), 0.25);
  EXPECT_EQ(model->parameters()[sns_hip::kGfb], 0.25);

  model->SetFromText("L", "0.0005");
  EXPECT_EQ(model->parameter("L"), 0.0005);
  model->SetFromText("gfb", "+2.5e-1");
  EXPECT_EQ(model->parameter("gfb"), 0.25);
  model->SetFromText("dEsyn", "-80");  // no domain: negative values are fine
  EXPECT_EQ(model->parameter("dEsyn"), -80.0);
  model->SetFromText("gfb", "0");  // non-negative admits zero
  EXPECT_EQ(model->parameter("gfb"), 0.0);

  model->SetChoice("friction", "omega");
  EXPECT_EQ(model->choice("friction"), "omega");
  EXPECT_EQ(model->choices()[sns_hip::kFriction], sns_hip::kFrictionOmega);
  model->SetFromText("friction", "theta");
  EXPECT_EQ(model->choice("friction"), "theta");
  EXPECT_EQ(model->choices()[sns_hip::kFriction], sns_hip::kFrictionTheta);
}

TEST(ParametersTest, CloneIsIndependent) {
  auto model = MakeBuiltinModel("sns-hip");
  auto copy = model->Clone();
  copy->SetParameter("gfb", 0.5);
  copy->SetChoice("friction", "omega");
  EXPECT_EQ(copy->parameter("gfb"), 0.5);
  EXPECT_EQ(model->parameter("gfb"), 0.1);
  EXPECT_EQ(model->choice("friction"), "theta");
}

TEST(ParametersTest, ParameterChangesTheField) {
  // dU1/dt contains I_app / Cm, so raising I_app by 1 nA raises it by exactly 1/5 mV/ms.
  auto model = MakeBuiltinModel("sns-hip");
  const Vector x = model->InitialState();
  const DiscreteState d = model->DiscreteAt(x);
  Vector before(model->num_states()), after(model->num_states());
  model->FreeField(d, x.data(), before.data());
  model->SetParameter("I_app", 1.0);
  model->FreeField(d, x.data(), after.data());
  // A few roundings of dU1/dt, which is of order 10 mV/ms here: 1e-13 is about 50 ulps of it.
  EXPECT_NEAR(after[sns_hip::kU1] - before[sns_hip::kU1], 0.2, 1e-13);
}

TEST(ParametersTest, FrictionChoiceSelectsTheFrictionSurface) {
  auto model = MakeBuiltinModel("sns-hip");
  Vector x = model->InitialState();
  x[sns_hip::kTheta] = 0.3;
  x[sns_hip::kOmega] = -2.0;
  const DiscreteState by_theta = model->DiscreteAt(x);
  // The surface is the state component itself: exact.
  EXPECT_EQ(model->Surface(sns_hip::kFrictionSign, by_theta, x.data()), 0.3);
  EXPECT_EQ(by_theta.side[sns_hip::kFrictionSign], 1);

  model->SetChoice("friction", "omega");
  const DiscreteState by_omega = model->DiscreteAt(x);
  EXPECT_EQ(by_omega.choice[sns_hip::kFriction], sns_hip::kFrictionOmega);
  EXPECT_EQ(model->Surface(sns_hip::kFrictionSign, by_omega, x.data()), -2.0);
  EXPECT_EQ(by_omega.side[sns_hip::kFrictionSign], -1);
}

TEST(ParametersTest, UnknownNameIsNamed) {
  auto model = MakeBuiltinModel("sns-hip");
  const auto names_it = AllOf(HasSubstr("'nope'"), HasSubstr("'sns-hip'"));
  EXPECT_THAT(InputErrorMessage([&] { model->SetParameter("nope", 1.0); }),
              AllOf(names_it, HasSubstr("gfb"), HasSubstr("friction")));
  EXPECT_THAT(InputErrorMessage([&] { model->SetFromText("nope", "1"); }),
              AllOf(names_it, HasSubstr("gfb")));
  EXPECT_THAT(InputErrorMessage([&] { model->SetChoice("nope", "omega"); }), names_it);
  EXPECT_THAT(InputErrorMessage([&] { model->parameter("nope"); }), names_it);
  EXPECT_THAT(InputErrorMessage([&] { model->choice("nope"); }), names_it);
}

TEST(ParametersTest, NonFiniteValueIsRejected) {
  auto model = MakeBuiltinModel("sns-hip");
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto finite = AllOf(HasSubstr("'gfb'"), HasSubstr("finite"));
  EXPECT_THAT(InputErrorMessage([&] { model->SetParameter("gfb", inf); }), finite);
  EXPECT_THAT(InputErrorMessage([&] { model->SetParameter("gfb", nan); }), finite);
  EXPECT_THAT(InputErrorMessage([&] { model->SetFromText("gfb", "inf"); }), finite);
  EXPECT_THAT(InputErrorMessage([&] { model->SetFromText("gfb", "-inf"); }), finite);
  EXPECT_THAT(InputErrorMessage([&] { model->SetFromText("gfb", "nan"); }), finite);
  EXPECT_THAT(InputErrorMessage([&] { model->SetFromText("dEsyn", "1e999"); }),
              HasSubstr("'dEsyn'"));
  // A rejected value leaves the parameter as it was.
  EXPECT_EQ(model->parameter("gfb"), 0.1);
}

TEST(ParametersTest, TextThatIsNotANumberIsRejected) {
  auto model = MakeBuiltinModel("sns-hip");
  for (const std::string_view text : {"abc", "1.5x", "", " 1", "1 ", "+", "0x10", "1,5", "--1"}) {
    std::string quoted = "'";
    quoted.append(text).append("'");
    EXPECT_THAT(InputErrorMessage([&] { model->SetFromText("gfb", text); }),
                AllOf(HasSubstr("'gfb'"), HasSubstr(quoted), HasSubstr("not a number")))
        << "text '" << text << "'";
  }
  EXPECT_EQ(model->parameter("gfb"), 0.1);
}

TEST(ParametersTest, DomainViolationIsRejected) {
  auto model = MakeBuiltinModel("sns-hip");
  const auto positive = AllOf(HasSubstr("'L'"), HasSubstr("positive"));
  EXPECT_THAT(InputErrorMessage([&] { model->SetParameter("L", 0.0); }), positive);
  EXPECT_THAT(InputErrorMessage([&] { model->SetParameter("L", -1.0); }), positive);
  EXPECT_THAT(InputErrorMessage([&] { model->SetFromText("L", "-0"); }), positive);
  EXPECT_THAT(InputErrorMessage([&] { model->SetParameter("gfb", -0.1); }),
              AllOf(HasSubstr("'gfb'"), HasSubstr("non-negative")));
  EXPECT_EQ(model->parameter("L"), 0.000463);
  EXPECT_EQ(model->parameter("gfb"), 0.1);

  auto square = MakeBuiltinModel("square-walls");
  EXPECT_THAT(InputErrorMessage([&] { square->SetFromText("w", "-1"); }),
              AllOf(HasSubstr("'w'"), HasSubstr("positive")));
}

TEST(ParametersTest, ChoiceValueMustBeAllowed) {
  auto model = MakeBuiltinModel("sns-hip");
  EXPECT_THAT(InputErrorMessage([&] { model->SetChoice("friction", "foo"); }),
              AllOf(HasSubstr("'friction'"), HasSubstr("'foo'"), HasSubstr("theta|omega")));
  EXPECT_THAT(InputErrorMessage([&] { model->SetFromText("friction", "1"); }),
              AllOf(HasSubstr("'friction'"), HasSubstr("theta|omega")));
  EXPECT_EQ(model->choice("friction"), "theta");
}

TEST(ParametersTest, UnknownModelListsTheKnownOnes) {
  EXPECT_THAT(InputErrorMessage([] { MakeBuiltinModel("nope"); }),
              AllOf(HasSubstr("'nope'"), HasSubstr("sns-hip"), HasSubstr("stuart-landau"),
                    HasSubstr("square-walls")));
}

}  // namespace
}  // namespace nsprc
