// The model-file loader: the surfaces it infers from the equations (kinks, jumps, nested and
// merged ones, none for parameters or smooth(...)), its exact derivatives against finite
// differences, and its errors, each at file:line:column.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "nsprc/model_file/file_model.h"
#include "test_util.h"

namespace nsprc {
namespace {

using ::testing::HasSubstr;
using testing::InputErrorMessage;

// A model file around an equation block (and extra TOML after it): states x and y, parameters a
// and b, phase zero where x rises through 0.
std::string File(const std::string& equations, const std::string& extra = "") {
  return "format = \"nsprc-model 1\"\n"
         "name = \"m\"\n"
         "state = [{ name = \"x\", init = 1 }, { name = \"y\" }]\n"
         "[parameters]\n"
         "a = 0.5\n"
         "b = { value = 2, domain = \"positive\" }\n"
         "[dynamics]\n"
         "equations = \"\"\"\n" +
         equations + "\n\"\"\"\n" + extra + "[phase]\nsurface = \"x\"\n";
}

model_file::CompiledModel Compile(const std::string& text) { return CompileModelText(text, "m.toml"); }

std::string ErrorOf(const std::string& text) {
  return InputErrorMessage([&] { Compile(text); });
}

std::vector<std::string> SurfaceNames(const model_file::CompiledModel& m) {
  std::vector<std::string> names;
  for (const auto& s : m.spec.surfaces) names.push_back(s.name + ":" + ToString(s.kind));
  return names;
}

TEST(ModelFileSurfaces, KinksAndJumpsAreFoundAndMerged) {
  const auto m = Compile(File("x' = y + min(x, a) + heav(y - 1)\n"
                              "y' = -x + max(x, a) + (a > x)"));
  // min and max of the same pair are one kink; a > x is the same surface as x - a, now a jump.
  EXPECT_THAT(SurfaceNames(m), ::testing::ElementsAre("x = a:jump", "y - 1 = 0:jump", "x = 0:marker"));
}

TEST(ModelFileSurfaces, ClipHasTwoKinksAndAbsOne) {
  const auto m = Compile(File("x' = y\ny' = -clip(x, -1, 1) - abs(y)"));
  EXPECT_THAT(SurfaceNames(m),
              ::testing::ElementsAre("x = 1:kink", "x = -1:kink", "y = 0:kink", "x = 0:marker"));
  // g of the lower corner read "x - -1".
  EXPECT_THAT(m.surface_functions, ::testing::ElementsAre("x - 1", "x + 1", "y", "x"));
}

// heav(if x > 0 then y - 1 else y + 1): the inner surface y - 1 (or y + 1) depends on the side of
// x = 0, so it is split into one smooth surface per branch.
TEST(ModelFileSurfaces, NestedConditionsAreSplitPerBranch) {
  const auto m = Compile(File("x' = y\ny' = -x + heav(if x > 0 then y - 1 else y + 1)"));
  ASSERT_EQ(m.spec.surfaces.size(), 3u);
  EXPECT_EQ(m.surface_functions[0], "x");
  EXPECT_EQ(m.surface_functions[1], "y - 1");
  EXPECT_EQ(m.surface_functions[2], "y + 1");
  const auto model = ModelFromCompiled(m);
  // Above x = 0 the field reads y - 1's side, below it y + 1's.
  DiscreteState d = model->DiscreteAt(Vector::Zero(2));
  const double x[2] = {0.5, 0.0};
  double f[2];
  d.side = {+1, -1, +1, +1};
  model->FreeField(d, x, f);
  EXPECT_EQ(f[1], -0.5 + 0.0);
  d.side = {-1, -1, +1, +1};
  model->FreeField(d, x, f);
  EXPECT_EQ(f[1], -0.5 + 1.0);
}

TEST(ModelFileSurfaces, ConditionsOnParametersAndSmoothAreNotSurfaces) {
  const auto m = Compile(File("x' = y + (if a > 0 then 1 else 0)\ny' = -x + smooth(max(x, 0))"));
  EXPECT_THAT(SurfaceNames(m), ::testing::ElementsAre("x = 0:marker"));
}

// and, or, not and if read their operands as truth values, as C and XPPAUT do: a comparison, or
// a value of the parameters that is true where not 0. They did arithmetic before: not(0.5) was
// 0.5, 2 and (x > 0) was 2, and if a then 1 else 0 was 0 for a = 0.3.
TEST(ModelFileLogic, ParametersAreTrueWhereNotZeroAndStatesAreRefused) {
  std::string model = File(
      "x' = (2 and (x > 0)) + 10*(not a) + 100*(if a then 1 else 0) + 1000*(0.5 or (y > 9))\n"
      "y' = (not ((x > 0) and (y < 1))) + 10*smooth(not a)");
  model.replace(model.find("a = 0.5"), 7, "a = 0.3");
  const auto m = ModelFromText(model, "m.toml");
  const double x[2] = {0.5, 2.0};
  const DiscreteState d = m->DiscreteAt(Vector::Map(x, 2));
  double f[2];
  m->FreeField(d, x, f);
  EXPECT_EQ(f[0], 1 + 0 + 100 + 1000);
  EXPECT_EQ(f[1], 1);
  for (const std::string e : {"not x", "x and (y > 0)", "(y > 0) or y", "sign(x) or (x > 1)"}) {
    EXPECT_THAT(ErrorOf(File("x' = " + e + "\ny' = -x")),
                HasSubstr("must be a comparison (such as x > 0)"))
        << e;
  }
  EXPECT_EQ(ErrorOf(File("x' = y\ny' = not x")),
            "m.toml:10:10: the operand of 'not' must be a comparison (such as x > 0) or combine "
            "comparisons with and, or, not");
}

TEST(ModelFileSurfaces, ANamedDefinitionNamesItsSurface) {
  const auto m = Compile(File("on = y >= a\nx' = y\ny' = -x + if on then 1 else 0",
                              "[surfaces]\non = \"the switch\"\n"));
  EXPECT_EQ(m.spec.surfaces[0].name, "on");
  EXPECT_EQ(m.spec.surfaces[0].description, "the switch");
  EXPECT_EQ(m.surface_origins[0], "m.toml:9:6");
}

// The phase surface of a file that is already a switching surface is that surface.
TEST(ModelFileSurfaces, APhaseSurfaceTheFieldSwitchesOnIsThatSurface) {
  const auto m = Compile(File("x' = y - sign(x)\ny' = -x"));
  ASSERT_EQ(m.spec.surfaces.size(), 1u);
  EXPECT_EQ(m.spec.surfaces[0].kind, SurfaceKind::kJump);
  EXPECT_EQ(m.spec.phase_reference.surface, 0);
  EXPECT_EQ(m.spec.phase_reference.direction, +1);
}

// sliding_exit names a comparison's definition: "falling" leaves into where it is false however
// the comparison is written (v0 < y made the surface v0 - y, and "falling" the other exit).
TEST(ModelFileSurfaces, ASlidingExitsDirectionIsTowardTheComparisonBeingTrue) {
  for (const std::string faster : {"y > a", "a < y"}) {
    SCOPED_TRACE(faster);
    std::string text = File("faster = " + faster + "\nx' = y\ny' = if faster then -x - 1 else 1 - x");
    text = text.substr(0, text.find("[phase]")) +
           "[phase]\nsliding_exit = \"faster\"\ndirection = \"falling\"\n";
    const auto m = Compile(text);
    const PhaseReference& phase = m.spec.phase_reference;
    ASSERT_TRUE(phase.sliding_exit);
    // Into y < a: g = y - a falls, a - y rises.
    const int expected = m.surface_functions[phase.surface] == "y - a" ? -1 : +1;
    EXPECT_EQ(phase.direction, expected) << m.surface_functions[phase.surface];
  }
}

// Surfaces found only in definitions that nothing uses are dropped, with a note.
TEST(ModelFileSurfaces, UnusedDefinitionsAddNoSurface) {
  const auto m = Compile(File("unused = max(y, 3)\nx' = y\ny' = -x"));
  EXPECT_THAT(SurfaceNames(m), ::testing::ElementsAre("x = 0:marker"));
  ASSERT_EQ(m.notes.size(), 1u);
  EXPECT_THAT(m.notes[0], HasSubstr("'unused' is defined but not used"));
}

// Every function's derivative (state and parameter Jacobians) against central differences.
TEST(ModelFileDerivatives, AgreeWithFiniteDifferences) {
  const auto model = ModelFromText(
      File("f(u, v) = u*v^2 + atan2(u, v)\n"
           "x' = exp(-x^2) + log(2 + y) + sqrt(3 + x) + sin(x)*cos(y) + tan(0.3*x) + f(x, b)\n"
           "y' = atan(x) + sinh(0.2*y) + cosh(0.1*x) + tanh(y) + asin(0.1*x) + acos(0.1*y) + "
           "b^x + log10(5 + a*x) + x^a + pow(2 + y, 1.5)"),
      "m.toml");
  const double x[2] = {0.7, -0.4};
  const DiscreteState d = model->DiscreteAt(Vector::Map(x, 2));
  Matrix j(2, 2), jp(2, 2);
  model->FreeJacobian(d, x, j.data());
  model->FreeParameterJacobian(d, x, jp.data());
  for (int k = 0; k < 2; ++k) {
    double xp[2] = {x[0], x[1]}, xm[2] = {x[0], x[1]};
    const double h = testing::CentralStep(x[k]);
    xp[k] += h;
    xm[k] -= h;
    double fp[2], fm[2];
    model->FreeField(d, xp, fp);
    model->FreeField(d, xm, fm);
    for (int i = 0; i < 2; ++i) EXPECT_NEAR(j(i, k), (fp[i] - fm[i]) / (2 * h), 1e-8) << i << k;
  }
  auto copy = model->Clone();
  for (int k = 0; k < 2; ++k) {
    const std::string name = model->spec().parameters[k].name;
    const double p = model->parameter(name);
    const double h = testing::CentralStep(p);
    double fp[2], fm[2];
    copy->SetParameter(name, p + h);
    copy->FreeField(d, x, fp);
    copy->SetParameter(name, p - h);
    copy->FreeField(d, x, fm);
    copy->SetParameter(name, p);
    for (int i = 0; i < 2; ++i) EXPECT_NEAR(jp(i, k), (fp[i] - fm[i]) / (2 * h), 1e-8) << i << k;
  }
}

// Initial values may be expressions of parameters, and follow them.
TEST(ModelFileStates, InitialValuesFollowTheParameters) {
  auto model = ModelFromText(
      "format = \"nsprc-model 1\"\nname = \"m\"\n"
      "state = [{ name = \"x\", init = \"2*a\" }]\n[parameters]\na = 1\n"
      "[dynamics]\nequations = \"x' = -x\"\n[phase]\nsurface = \"x - 1\"\n",
      "m.toml");
  EXPECT_EQ(model->InitialState()[0], 2.0);
  model->SetParameter("a", 3.0);
  EXPECT_EQ(model->InitialState()[0], 6.0);
}

TEST(ModelFileErrors, NameTheirPlace) {
  EXPECT_EQ(ErrorOf(File("x' = y)\ny' = -x")), "m.toml:9:7: expected the end of the statement, found ')'");
  EXPECT_EQ(ErrorOf(File("x' = yy\ny' = -x")),
            "m.toml:9:6: unknown name 'yy' (did you mean 'y'?)");
  EXPECT_EQ(ErrorOf(File("x' = y\ny' = -x + mx(x, 1)")),
            "m.toml:10:11: unknown function 'mx' (did you mean 'max'?)");
  EXPECT_EQ(ErrorOf(File("x' = y\ny' = -x + max(x)")), "m.toml:10:11: 'max' takes 2 arguments, got 1");
  EXPECT_EQ(ErrorOf(File("p = q\nq = p + x\nx' = p\ny' = -x")),
            "m.toml:10:5: definitions refer to each other in a cycle: p -> q -> p");
  EXPECT_EQ(ErrorOf(File("x' = y")), "m.toml:10:1: state 'y' has no equation (write y' = ...)");
  EXPECT_EQ(ErrorOf(File("x' = y\ny' = -x\nz' = 1")),
            "m.toml:11:1: 'z' is not a state (did you mean 'x' or 'y'?)");
  EXPECT_EQ(ErrorOf(File("x' = y\ny' = -x\nx' = 1")), "m.toml:11:1: state 'x' has a second equation");
  EXPECT_THAT(ErrorOf(File("x' = y\ny' = -x + t")),
              HasSubstr("m.toml:10:11: time 't' cannot appear in a model: models are autonomous"));
  EXPECT_THAT(ErrorOf(File("x' = y\ny' = -x + (x == 1)")), HasSubstr("m.toml:10:14: '==' and '!='"));
  EXPECT_EQ(ErrorOf(File("x' = y\ny' = -x + if x then 1 else 0")),
            "m.toml:10:14: the condition of 'if' must be a comparison (such as x > 0) or combine "
            "comparisons with and, or, not");
  EXPECT_EQ(ErrorOf(File("f(u) = f(u)\nx' = f(y)\ny' = -x")), "m.toml:9:8: function 'f' calls itself");
  EXPECT_EQ(ErrorOf(File("a = 1\nx' = y\ny' = -x")),
            "m.toml:9:1: 'a' is already defined (a state, parameter, definition or function)");
}

// An initial value that is no number at the default parameters names its place.
TEST(ModelFileErrors, AnInitialValueThatIsNotFinite) {
  std::string text = File("x' = y\ny' = -x");
  text.replace(text.find("init = 1"), 8, "init = \"1/(a - 0.5)\"");
  EXPECT_EQ(InputErrorMessage([&] { ModelFromText(text, "m.toml"); }),
            "m.toml:3:32: the initial value of 'x' is not finite at the default parameters");
}

// Finite at the defaults and not with a parameter set (--set, --params, nsprc.load(..., a=0.5)):
// the integrator said "initial state must have 2 finite values", naming neither.
TEST(ModelFileErrors, AnInitialValueThatIsNotFiniteWithTheParametersSet) {
  std::string text = File("x' = y\ny' = -x");
  text.replace(text.find("init = 1"), 8, "init = \"1/(a - 0.5)\"");
  text.replace(text.find("a = 0.5"), 7, "a = 1");
  const auto model = ModelFromText(text, "m.toml");
  EXPECT_EQ(model->InitialState()[0], 2.0);
  model->SetParameter("a", 0.5);
  model->SetParameter("b", 3.0);  // not read by the initial state: not named
  EXPECT_EQ(InputErrorMessage([&] { model->InitialState(); }),
            "m.toml:3:32: the initial value of 'x' is not finite with a = 0.5");
}

TEST(ModelFileErrors, TomlAndMetadata) {
  EXPECT_THAT(ErrorOf("format = \"nsprc-model 1\"\nname = \n"), HasSubstr("m.toml:2:"));
  EXPECT_EQ(ErrorOf(File("x' = y\ny' = -x", "colour = 1\n")),
            "m.toml:12:1: unknown key 'colour' (known here: equations)");
  EXPECT_EQ(ErrorOf("format = \"nsprc-model 2\"\n"),
            "m.toml:1:10: format must be \"nsprc-model 1\", got 'nsprc-model 2'");
  const std::string wall_file =
      File("x' = y\ny' = -x", "[[walls]]\nname = \"w\"\nc = \"1 - x*y\"\n");
  EXPECT_EQ(ErrorOf(wall_file), "m.toml:14:6: wall 'w': c is not affine in the states: 'x*y'");
  EXPECT_THAT(ErrorOf(File("x' = y\ny' = -x", "[phase2]\n")),
              HasSubstr("m.toml:12:2: unknown key 'phase2' (known here: format, name,"));
  EXPECT_EQ(ErrorOf(File("x' = y\ny' = -x", "[plot]\npanels = [[\"x\", \"yy\"]]\n")),
            "m.toml:13:17: 'yy' is not a state (did you mean 'y'?)");
}

// Two walls that are one constraint (c of one a positive or negative multiple of the other's)
// passed the loader and failed at run time as linear_flow_failed.
TEST(ModelFileErrors, WallsThatAreOneConstraint) {
  const auto walls = [](const std::string& c1, const std::string& c2) {
    return File("x' = y\ny' = -x", "[[walls]]\nname = \"w1\"\nc = \"" + c1 +
                                       "\"\n[[walls]]\nname = \"w2\"\nc = \"" + c2 + "\"\n");
  };
  EXPECT_EQ(ErrorOf(walls("1 - x", "2 - 2*x")),
            "m.toml:17:6: walls 'w1' and 'w2' are the same constraint (parallel normals, one zero "
            "set): keep one");
  EXPECT_THAT(ErrorOf(walls("b - x + 0*y", "x/b - 1")),
              HasSubstr("m.toml:17:6: walls 'w1' and 'w2' face each other on one zero set"));
  // Parallel with another zero set, or through one point with another normal: both may hold.
  EXPECT_NO_THROW(Compile(walls("1 - x", "3 - 2*x")));
  EXPECT_NO_THROW(Compile(walls("1 - x", "1 - x + a*y")));
}

// The file around the equations with `from` replaced by `to`.
std::string FileWith(const std::string& from, const std::string& to) {
  std::string text = File("x' = y\ny' = -x");
  return text.replace(text.find(from), from.size(), to);
}

// A default outside the parameter's own domain passed the loader and ran, while --set refused
// the same value.
TEST(ModelFileErrors, ADefaultOutsideItsDomain) {
  const std::string b = "b = { value = 2, domain = \"positive\" }";
  EXPECT_EQ(ErrorOf(FileWith(b, "b = { value = -1, domain = \"positive\" }")),
            "m.toml:6:15: parameter 'b' must be positive (its domain), got -1");
  EXPECT_EQ(ErrorOf(FileWith(b, "b = { value = -0.5, domain = \"nonnegative\" }")),
            "m.toml:6:15: parameter 'b' must be non-negative (its domain), got -0.5");
  EXPECT_NO_THROW(Compile(FileWith(b, "b = { value = 0, domain = \"nonnegative\" }")));
}

// A state, parameter or choice named as what the equations read as themselves was accepted:
// sin(t) read a parameter t, 2*pi*y a parameter pi = 3, and a state 'and' failed at its first
// use with "expected a value, found 'and'".
TEST(ModelFileErrors, ReservedNamesAreRefusedWhereDeclared) {
  EXPECT_EQ(ErrorOf(FileWith("a = 0.5", "t = 0.5")),
            "m.toml:5:1: 't' is the time, and models are autonomous");
  EXPECT_EQ(ErrorOf(FileWith("a = 0.5", "pi = 3")), "m.toml:5:1: 'pi' is predefined");
  EXPECT_EQ(ErrorOf(FileWith("a = 0.5", "exp = 1")), "m.toml:5:1: 'exp' is a built-in function");
  EXPECT_EQ(ErrorOf(FileWith("a = 0.5", "then = 1")), "m.toml:5:1: 'then' is a keyword");
  EXPECT_EQ(ErrorOf(FileWith("name = \"y\"", "name = \"and\"")), "m.toml:3:45: 'and' is a keyword");
  EXPECT_EQ(ErrorOf(FileWith("name = \"y\"", "name = \"t\"")),
            "m.toml:3:45: 't' is the time, and models are autonomous");
  EXPECT_EQ(ErrorOf(File("x' = y\ny' = -x", "[choices.sign]\nvalues = [\"u\", \"v\"]\n"
                                            "equations.u = \"c = 1\"\nequations.v = \"c = 2\"\n")),
            "m.toml:12:10: 'sign' is a built-in function");
  // Definitions, as before, with the same reasons.
  EXPECT_EQ(ErrorOf(File("pi = 3\nx' = y\ny' = -x")), "m.toml:9:1: 'pi' is predefined");
  EXPECT_EQ(ErrorOf(File("t = 3\nx' = y\ny' = -x")),
            "m.toml:9:1: 't' is the time, and models are autonomous");
}

// t_end = 1e15, 1e308 or 1e-300 passed the loader, and the cycle search failed with
// step_too_small, a non-finite field or CV_ILL_INPUT.
TEST(ModelFileErrors, ARunLengthWithinTheFilesBounds) {
  const auto with_t_end = [](const std::string& t_end) {
    return FileWith("name = \"m\"\n", "name = \"m\"\nt_end = " + t_end + "\n");
  };
  EXPECT_EQ(ErrorOf(with_t_end("1e15")),
            "m.toml:3:9: t_end = 1e+15 is beyond 1e+12, the longest run a model file takes: "
            "measure time in a longer unit");
  EXPECT_THAT(ErrorOf(with_t_end("1e308")), HasSubstr("m.toml:3:9: t_end = 1e+308 is beyond"));
  EXPECT_EQ(ErrorOf(with_t_end("1e-300")),
            "m.toml:3:9: t_end = 1e-300 is below 1e-12, the shortest run a model file takes: "
            "measure time in a shorter unit");
  EXPECT_EQ(ErrorOf(with_t_end("0")), "m.toml:3:9: t_end must be a positive number");
  EXPECT_EQ(Compile(with_t_end("1e12")).spec.default_t_end, 1e12);
  EXPECT_EQ(Compile(with_t_end("1e-12")).spec.default_t_end, 1e-12);
}

// display_scale = 0 passed the loader, and the iPRC's plot in display units (which divides by it)
// failed in gnuplot.
TEST(ModelFileErrors, ADisplayScaleOfZero) {
  EXPECT_EQ(ErrorOf(FileWith("name = \"y\"", "name = \"y\", display_scale = 0")),
            "m.toml:3:66: display_scale must not be 0");
}

// TOML's nan and inf were written as text and read back as names: "unknown name 'nan' (did you
// mean 'tan'?)".
TEST(ModelFileErrors, AnInitialNumberThatIsNotFinite) {
  EXPECT_EQ(ErrorOf(FileWith("init = 1", "init = nan")),
            "m.toml:3:31: the initial value of 'x' is not finite");
  EXPECT_EQ(ErrorOf(FileWith("init = 1", "init = -inf")),
            "m.toml:3:31: the initial value of 'x' is not finite");
}

// A name of 100 000 characters was accepted and failed only at the default output folder.
TEST(ModelFileErrors, ANameOfAtMost200Characters) {
  EXPECT_NO_THROW(Compile(FileWith("\"m\"", "\"" + std::string(200, 'm') + "\"")));
  EXPECT_EQ(ErrorOf(FileWith("\"m\"", "\"" + std::string(100000, 'm') + "\"")),
            "m.toml:2:8: the name is 100000 characters long, at most 200");
}

TEST(ModelFileErrors, PhaseAndFiles) {
  const std::string no_state = "format = \"nsprc-model 1\"\nname = \"m\"\n"
                               "state = [{ name = \"x\" }]\n[parameters]\na = 1\n"
                               "[dynamics]\nequations = \"x' = -x\"\n[phase]\nsurface = \"a\"\n";
  EXPECT_EQ(ErrorOf(no_state), "m.toml:9:12: the phase surface does not depend on the state");
  EXPECT_EQ(InputErrorMessage([] { LoadModelFile("no/such/model.toml"); }),
            "model file 'no/such/model.toml' does not exist");
}

}  // namespace
}  // namespace nsprc
