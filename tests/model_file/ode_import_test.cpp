// XPPAUT .ode files converted to model files: the fixtures in ode/ (written in XPPAUT's
// documented syntax) give valid TOML with the expected equations, each refusal names its file,
// line and column, and no input crashes the importer.

#include "nsprc/model_file/ode_import.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <fstream>
#include <iterator>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "nsprc/model/errors.h"
#include "test_util.h"

namespace nsprc {
namespace {

using ::testing::AllOf;
using ::testing::Contains;
using ::testing::HasSubstr;
using testing::InputErrorMessage;
using ::testing::Not;
using ::testing::StartsWith;

std::string ReadFixture(const std::string& name) {
  std::ifstream in(std::string(NSPRC_ODE_DIR) + "/" + name, std::ios::binary);
  EXPECT_TRUE(in) << "missing fixture " << name;
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

OdeImport ImportFixture(const std::string& name) {
  return ImportOde(ReadFixture(name), name, name.substr(0, name.find('.')));
}

OdeImport ImportText(const std::string& text) { return ImportOde(text, "t.ode", "t"); }

std::string ErrorOf(const std::string& text) {
  return InputErrorMessage([&] { ImportText(text); });
}

// The model file as TOML (a failure if it is not TOML).
toml::table Parse(const OdeImport& result) {
  try {
    return toml::parse(result.toml);
  } catch (const toml::parse_error& e) {
    ADD_FAILURE() << "not TOML: " << e.description() << "\n" << result.toml;
    return {};
  }
}

std::string Equations(const OdeImport& result) {
  return Parse(result)["dynamics"]["equations"].value_or(std::string("(none)"));
}

struct State {
  std::string name;
  std::string init;
  bool operator==(const State&) const = default;
};

std::ostream& operator<<(std::ostream& os, const State& s) {
  return os << s.name << " = " << s.init;
}

std::vector<State> States(const OdeImport& result) {
  std::vector<State> states;
  const toml::table model = Parse(result);
  if (const auto* array = model["state"].as_array()) {
    for (const auto& entry : *array) {
      const auto* table = entry.as_table();
      if (table == nullptr) continue;
      states.push_back(
          {(*table)["name"].value_or(std::string()), (*table)["init"].value_or(std::string())});
    }
  }
  return states;
}

std::optional<double> ParameterValue(const OdeImport& result, const std::string& name) {
  return Parse(result)["parameters"][name]["value"].value<double>();
}

// The right-hand side of x' in a model whose parameters are a, b and c.
std::string Translate(const std::string& rhs) {
  const OdeImport result = ImportText("x'=" + rhs + "\npar a=1, b=2, c=3\ninit x=0\n");
  const std::string equations = Equations(result);
  const size_t start = equations.find("x' = ");
  if (start == std::string::npos) return "(no x' in " + equations + ")";
  return equations.substr(start + 5, equations.find('\n', start) - start - 5);
}

// ---- the fixtures ----

TEST(OdeImport, FitzHughNagumo) {
  const OdeImport result = ImportFixture("fhn.ode");
  const toml::table model = Parse(result);
  EXPECT_EQ(model["format"].value_or(std::string()), "nsprc-model 1");
  EXPECT_EQ(model["name"].value_or(std::string()), "fhn");
  EXPECT_EQ(model["title"].value_or(std::string()), "fhn.ode (imported from XPPAUT)");
  EXPECT_EQ(model["time_unit"].value_or(std::string()), "1");
  EXPECT_EQ(model["t_end"].value_or(0.0), 500);
  EXPECT_EQ(States(result), (std::vector<State>{{"v", "-1"}, {"w", "1"}}));
  EXPECT_EQ(ParameterValue(result, "eps"), 0.08);
  // Parameters in the order of the file.
  EXPECT_THAT(result.toml, HasSubstr("[parameters]\ni0 = { value = 0.5 }\na = { value = 0.7 }\n"
                                     "b = { value = 0.8 }\neps = { value = 0.08 }\n"));
  EXPECT_EQ(Equations(result),
            "v' = v - v^3/3 - w + i0\n"
            "w' = eps*(v + a - b*w)\n");
  EXPECT_EQ(model["phase"]["surface"].value_or(std::string()), "v + 1");
  EXPECT_EQ(model["phase"]["direction"].value_or(std::string()), "rising");
  EXPECT_THAT(result.toml, HasSubstr("# Chosen by the importer (XPPAUT files have no phase "
                                     "reference): check it.\n[phase]\n"));
  EXPECT_THAT(result.notes,
              Contains("XPPAUT options ignored (nsprc sets its own numerics and plots): dt=.1"));
  EXPECT_THAT(result.notes, Contains(StartsWith("[phase] chosen by the importer")));
}

TEST(OdeImport, OnlyDocumentedKeys) {
  for (const char* file :
       {"fhn.ode", "morris_lecar.ode", "relay.ode", "functions.ode", "continued.ode"}) {
    SCOPED_TRACE(file);
    const toml::table model = Parse(ImportFixture(file));
    for (const auto& [key, value] : model) {
      EXPECT_THAT((std::vector<std::string>{"format", "name", "title", "time_unit", "t_end",
                                            "state", "parameters", "dynamics", "phase"}),
                  Contains(std::string(key.str())));
    }
    EXPECT_TRUE(model["dynamics"]["equations"].is_string());
    EXPECT_TRUE(model["phase"]["surface"].is_string());
  }
}

TEST(OdeImport, MorrisLecar) {
  const OdeImport result = ImportFixture("morris_lecar.ode");
  EXPECT_EQ(States(result), (std::vector<State>{{"v", "-29.5"}, {"w", "0.12"}}));
  EXPECT_EQ(Parse(result)["t_end"].value_or(0.0), 400);
  EXPECT_EQ(ParameterValue(result, "phi"), 0.067);
  EXPECT_EQ(ParameterValue(result, "vk"), -84);
  // Functions first, then the aux quantity (a definition), then the equations.
  EXPECT_EQ(Equations(result),
            "minf(v) = 0.5*(1 + tanh((v - v1)/v2))\n"
            "winf(v) = 0.5*(1 + tanh((v - v3)/v4))\n"
            "tauw(v) = 1/cosh((v - v3)/(2*v4))\n"
            "ica = gca*minf(v)*(v - vca)  # aux in XPPAUT: not written by nsprc\n"
            "v' = (i + gl*(vl - v) + gk*w*(vk - v) + gca*minf(v)*(vca - v))/c\n"
            "w' = phi*(winf(v) - w)/tauw(v)\n");
  EXPECT_EQ(Parse(result)["phase"]["surface"].value_or(std::string()), "v + 29.5");
  EXPECT_THAT(result.notes,
              Contains("morris_lecar.ode:12:5: aux 'ica' is written as a definition: nsprc does "
                       "not write aux outputs"));
  EXPECT_THAT(result.notes,
              Contains("XPPAUT options ignored (nsprc sets its own numerics and plots): dt=.25, "
                       "xlo=-75, xhi=45, ylo=-.1, yhi=.6, xp=v, yp=w, maxstor=100000"));
}

TEST(OdeImport, RelayWithSignHeavAndIf) {
  const OdeImport result = ImportFixture("relay.ode");
  EXPECT_EQ(Equations(result),
            "kick = if x > xs then k*heav(y) else 0\n"
            "x' = y\n"
            "y' = -(omega^2)*(x - b*sign(y)) - 2*zeta*omega*y + kick\n");
  EXPECT_EQ(ParameterValue(result, "xs"), 2);  // a list separated by blanks
  EXPECT_EQ(ParameterValue(result, "k"), 0);
  EXPECT_EQ(Parse(result)["phase"]["surface"].value_or(std::string()), "x");  // x(0) = 0
}

TEST(OdeImport, FunctionsNumbersAndCase) {
  const OdeImport result = ImportFixture("functions.ode");
  // Names are written as declared (XPPAUT is case-insensitive: G(X,Y) is g(x,y)); numbers and
  // derived parameters are definitions; ** is ^.
  EXPECT_EQ(Equations(result),
            "twopi = 6.283185307179586\n"
            "half = 0.5\n"
            "f(u, v) = u - u^3/3 - v\n"
            "g(u, v) = eps*(u + A)\n"
            "omega = twopi*half\n"
            "x' = omega*f(x, y)\n"
            "y' = omega*g(x, y)\n");
  EXPECT_EQ(States(result), (std::vector<State>{{"x", "2"}, {"y", "0"}}));
  EXPECT_EQ(Parse(result)["t_end"].value_or(0.0), 20);  // XPPAUT's default: no @ total
  EXPECT_THAT(result.notes, Contains("no '@ total': t_end = 20 (XPPAUT's default)"));
}

// Some editors begin a UTF-8 file with a byte order mark: it is not part of the text.
TEST(OdeImport, AByteOrderMarkIsSkipped) {
  const OdeImport with = ImportOde("\xEF\xBB\xBFx'=-x\ninit x=1\n", "bom.ode", "bom");
  const OdeImport without = ImportOde("x'=-x\ninit x=1\n", "bom.ode", "bom");
  EXPECT_EQ(with.toml, without.toml);
}

TEST(OdeImport, ContinuationLines) {
  const OdeImport result = ImportFixture("continued.ode");
  EXPECT_EQ(Equations(result),
            "x' = mu*x - omega*y - (x^2 + y^2)*x\n"
            "y' = omega*x + mu*y - (x^2 + y^2)*y\n");
  EXPECT_EQ(ParameterValue(result, "omega"), 2);
  EXPECT_EQ(States(result), (std::vector<State>{{"x", "1"}, {"y", "0"}}));
  EXPECT_EQ(Parse(result)["t_end"].value_or(0.0), 50);
  EXPECT_THAT(result.notes,
              Contains("XPPAUT options ignored (nsprc sets its own numerics and plots): dt=0.05"));
}

// global SIGN CONDITION {STATE=EXPR;...} becomes a reset, and phase zero just after it.
TEST(OdeImport, GlobalFlagsAreResets) {
  const toml::table model = Parse(ImportFixture("lif.ode"));
  const toml::table* reset = model["resets"][0].as_table();
  ASSERT_NE(reset, nullptr);
  EXPECT_EQ((*reset)["name"].value_or(std::string()), "global_1");
  EXPECT_EQ((*reset)["guard"].value_or(std::string()), "v - vth");
  EXPECT_EQ((*reset)["direction"].value_or(std::string()), "rising");
  EXPECT_EQ((*reset)["set"].value_or(std::string()), "v = vr\nw = w + b");
  EXPECT_EQ(model["phase"]["reset"].value_or(std::string()), "global_1");
  EXPECT_THAT(ErrorOf("v'=-v\nglobal -1 v {u=0}\n"),
              HasSubstr("t.ode:2:14: 'global' sets 'u', which is not a state"));
  EXPECT_THAT(ErrorOf("v'=-v\nglobal 1 v {v=0\n"), HasSubstr("t.ode:2:12: '{' of 'global' is never closed"));
  EXPECT_THAT(ErrorOf("v'=-v\nglobal 1 v v=0\n"),
              HasSubstr("t.ode:2:1: expected 'global SIGN CONDITION {STATE=EXPR;...}'"));
}

// XPPAUT applies a global's assignments in order, each seeing what the ones before it set; the
// reset reads every state from before it, so the earlier assignments are substituted (w = w + v
// after v = 0 adds nothing; it used to add the v at the threshold). The condition may be braced.
TEST(OdeImport, GlobalAssignmentsInOrderAndABracedCondition) {
  const OdeImport result =
      ImportText("v'=1.5-v\nw'=-w\nu'=0\nglobal 1 {v-1} {v=0; w=w+v; u=u+w}\n");
  const toml::table model = Parse(result);
  const toml::table* reset = model["resets"][0].as_table();
  ASSERT_NE(reset, nullptr);
  EXPECT_EQ((*reset)["guard"].value_or(std::string()), "v - 1");
  EXPECT_EQ((*reset)["set"].value_or(std::string()), "v = 0\nw = w + (0)\nu = u + (w + (0))");
  EXPECT_THAT(result.notes, Contains(HasSubstr("'w' is set after the assignments before it")));
  EXPECT_THAT(result.notes, Contains(HasSubstr("[phase] chosen by the importer (XPPAUT files have "
                                               "none): just after the first reset, 'global_1'")));
  EXPECT_THAT(ErrorOf("v'=-v\nglobal 1 {v} x {v=0}\n"),
              HasSubstr("unexpected text between the braced condition and the assignments"));
}

TEST(OdeImport, StateWithoutInitialValueStartsAtZero) {
  const OdeImport result = ImportFixture("missing_init.ode");
  EXPECT_EQ(States(result), (std::vector<State>{{"v", "1"}, {"w", "0"}}));
  EXPECT_THAT(result.notes, Contains("missing_init.ode:3:1: state 'w' has no initial value: 0 "
                                     "(XPPAUT's default)"));
  EXPECT_THAT(result.toml, HasSubstr("# note: missing_init.ode:3:1: state 'w' has no initial"));
}

// ---- refusals, each at its file, line and column ----

TEST(OdeImport, RefusalsNameFileLineAndColumn) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"bad_time.ode", "3:21: time 't' is not supported: nsprc models are autonomous"},
      {"bad_table.ode", "2:1: tables ('table') are not supported"},
      {"bad_wiener.ode", "1:1: noise ('wiener') is not supported: nsprc models are deterministic"},
      {"bad_global.ode",
       "4:8: 'global 0' (a reset at crossings both ways) is not supported: give 1 (rising) or -1 "
       "(falling)"},
      {"bad_markov.ode", "2:1: Markov variables ('markov') are not supported"},
      {"bad_volt.ode", "1:1: Volterra equations ('volt') are not supported"},
      {"bad_special.ode", "2:1: 'special' (network and convolution functions) is not supported"},
      {"bad_bdry.ode", "3:1: boundary conditions ('bdry') are not supported"},
      {"bad_set.ode", "3:1: named sets of values ('set') are not supported"},
      {"bad_array.ode", "2:2: arrays ('x[1..n]') are not supported"},
      {"bad_delay.ode", "1:9: delay equations ('delay') are not supported"},
      {"bad_sum.ode", "1:9: 'sum(...)of(...)' is not supported"},
      {"bad_ran.ode",
       "1:9: random numbers ('ran') are not supported: nsprc models are "
       "deterministic"},
      {"bad_normal.ode",
       "1:9: random numbers ('normal') are not supported: nsprc models are "
       "deterministic"},
      {"bad_flr.ode",
       "1:8: 'flr' is not supported: it jumps at every integer, not on a few switching surfaces"},
      {"bad_mod.ode",
       "2:9: 'mod' is not supported: it jumps once a period, not on a few switching surfaces"},
      {"bad_equal.ode",
       "2:12: '==' is not supported: an equality holds on a set the flow crosses in no time"},
      {"bad_not_equal.ode",
       "2:14: '!=' is not supported: an equality holds on a set the flow crosses in no time"},
      {"bad_init_without_equation.ode",
       "2:11: initial value for 'z', which has no equation (write z'=...)"},
      {"bad_case.ode",
       "3:11: 'gk' and 'gK' (line 3) differ only in case: XPPAUT reads them as one name"},
  };
  for (const auto& [file, problem] : cases) {
    SCOPED_TRACE(file);
    EXPECT_EQ(InputErrorMessage([&] { ImportFixture(file); }), file + ":" + problem);
  }
}

TEST(OdeImport, StatementErrors) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "t.ode:1:1: no differential equations (x'=... or dx/dt=...)"},
      {"x'=-x\nfoo bar\n", "t.ode:2:1: unknown statement 'foo'"},
      // XPPAUT's u=g(1) after v=0 reads the new v through g; nsprc's reset would read the old.
      {"v'=1\nu'=0\ng(x)=x+v\nglobal 1 v-30 {v=0;u=g(1)}\n",
       "t.ode:4:22: 'u' = ... reads 'v' through 'g', and 'v' is set before it in this reset: "
       "XPPAUT would read the new value there; write that value into the assignment in place of "
       "'g'"},
      {"x'=-x\nx'=x\n", "t.ode:2:1: second equation for 'x' (the first is at line 1)"},
      {"par a=1\na=2\nx'=-x\n", "t.ode:2:1: 'a' is already declared at line 1 (as a parameter)"},
      {"par exp=1\n", "t.ode:1:5: 'exp' is reserved (a function or keyword of XPPAUT or nsprc)"},
      {"par smooth=1\n",
       "t.ode:1:5: 'smooth' is reserved (a function or keyword of XPPAUT or nsprc)"},
      // The model file's reader refuses the same names: noevent was written as a parameter.
      {"par noevent=1\n",
       "t.ode:1:5: 'noevent' is reserved (a function or keyword of XPPAUT or nsprc)"},
      {"_a=1\n", "t.ode:1:1: '_a' is not a valid name: names start with a letter"},
      {"#include lib.inc\nx'=-x\n",
       "t.ode:1:1: include files ('#include') are not supported: paste the file in place"},
      {"x'=y\n0=x+y\n", "t.ode:2:1: algebraic equations ('0=...') are not supported"},
      {"x(t+1)=x/2\n", "t.ode:1:3: difference equations ('x(t+1)=...') are not supported"},
      {"s(t)=sin(t)\n",
       "t.ode:1:3: 's(t)=...' (a Volterra equation or a function of time) is not supported: "
       "nsprc models are autonomous"},
      {"%[1..3]\nx[j]'=-x[j]\n%\n", "t.ode:1:1: array blocks ('%[1..n]') are not supported"},
      {"par a[1..2]=1\n", "t.ode:1:6: arrays ('x[1..n]') are not supported"},
      {"x'=-x\n@ total=-1\n", "t.ode:2:9: total must be a positive number, found '-1'"},
      // A t_end the model file's reader refuses.
      {"x'=-x\n@ total=1e308\n",
       "t.ode:2:9: total = 1e308 is beyond 1e+12, the longest run a model file takes: measure "
       "time in a longer unit"},
      {"x'=-x\n@ total\n", "t.ode:2:8: expected '=' after option 'total'"},
      {"par a=b\n", "t.ode:1:7: expected a number, found 'b'"},
      {"x'=-x\ninit x\n",
       "t.ode:2:7: expected '=' and a value after 'x', found the end of the "
       "line"},
      {"x'=-x\ninit a=1\npar a=2\n",
       "t.ode:2:6: initial value for 'a', which is a parameter, "
       "not a state"},
      {"f(u,u)=u\nx'=f(x)\n", "t.ode:1:5: argument 'u' appears twice"},
      {"f(u,t)=u\n",
       "t.ode:1:5: 't' is time in XPPAUT and cannot be declared: nsprc models are autonomous"},
      {"f()=1\n", "t.ode:1:3: expected the name of an argument, found ')'"},
      {"dx/dy=1\n", "t.ode:1:1: expected dX/dt=... or a definition NAME=..."},
      {"x'=-x\naux 1=x\n", "t.ode:2:5: expected a name after 'aux', found '1'"},
      // XPPAUT reads 0x10 as 16: refused, not read as 0 and a parameter x10.
      {"x'=-x\npar a=0x10\n",
       "t.ode:2:7: hexadecimal number '0x10' is not supported: write it in decimal"},
      {"x'=-x\npar a=-0X1f, b=2\n",
       "t.ode:2:8: hexadecimal number '0X1f' is not supported: write it in decimal"},
      {"x'=-x\npar a=1e\n",
       "t.ode:2:7: '1e' is not a number (digits, then perhaps a fraction and an exponent, as "
       "1.5e-3)"},
      {"x'=2x\n",
       "t.ode:1:4: '2x' is not a number (digits, then perhaps a fraction and an exponent, as "
       "1.5e-3)"},
      {"x'=-x\npar \xce\xb1=1\n",
       "t.ode:2:5: '\xce\xb1' is not ASCII: names are ASCII letters, digits and _"},
      {"x'=-x\npar a\xe2\x82\x81=1\n",
       "t.ode:2:6: '\xe2\x82\x81' is not ASCII: names are ASCII letters, digits and _"},
      {"x'=-x\npar \xe9=1\n",
       "t.ode:2:5: unexpected byte 0xE9 (not ASCII: names are ASCII letters, digits and _)"},
  };
  for (const auto& [text, message] : cases) {
    SCOPED_TRACE(text);
    EXPECT_EQ(ErrorOf(text), message);
  }
}

TEST(OdeImport, ExpressionErrors) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"x'=y\n", "t.ode:1:4: unknown name 'y'"},
      {"x'=max(x)\n", "t.ode:1:4: 'max' takes 2 arguments, not 1"},
      {"f(u)=u\nx'=f(x,x)\n", "t.ode:2:4: 'f' takes 1 argument, not 2"},
      {"x'=exp\n", "t.ode:1:4: 'exp' is a function: call it with its argument"},
      {"f(u)=u\nx'=f\n", "t.ode:2:4: 'f' is a function: call it with its argument"},
      {"par a=1\nx'=a(x)\n", "t.ode:2:4: 'a' is not a function"},
      {"x'=\n", "t.ode:1:4: expected an expression, found the end of the line"},
      {"x'=(x\n", "t.ode:1:6: expected ')', found the end of the line"},
      {"x'=x)\n", "t.ode:1:5: unexpected ')'"},
      {"x'=x $ 1\n", "t.ode:1:6: unexpected '$'"},
      {"x'=x\x01\n", "t.ode:1:5: unexpected byte 0x01"},
      {"x'=if(x>0)then(1)\n",
       "t.ode:1:18: expected 'else' after then(...), found the end of the line"},
      {"x'=if x>0 then 1 else 0\n", "t.ode:1:7: expected '(' after 'if', found 'x'"},
      {"x'=then\n", "t.ode:1:4: unexpected 'then' (XPPAUT writes if(c)then(a)else(b))"},
      {"x'=1e999\n", "t.ode:1:4: number '1e999' is out of range"},
      {"x'=arg1\n",
       "t.ode:1:4: XPPAUT's positional arguments ('arg1') are not supported: name the "
       "function's arguments"},
      {"x'=-x\nx(0)=y\ny'=x\n",
       "t.ode:2:6: the initial value of 'x' may use only numbers and parameters: 'y' is a state"},
      {"a=b\nb=a+1\nx'=a\n", "t.ode:2:3: definitions form a cycle: 'a' -> 'b' -> 'a'"},
      {"f(u)=f(u)\nx'=f(x)\n", "t.ode:1:6: definitions form a cycle: 'f' -> 'f'"},
      {"x'=besselj(0,x)\n", "t.ode:1:4: 'besselj' has no nsprc equivalent"},
      {"x'=int{x}\n", "t.ode:1:4: Volterra integrals ('int') are not supported"},
  };
  for (const auto& [text, message] : cases) {
    SCOPED_TRACE(text);
    EXPECT_EQ(ErrorOf(text), message);
  }
}

TEST(OdeImport, NestingAndLengthAreBounded) {
  EXPECT_THAT(ErrorOf("x'=" + std::string(500, '(') + "x" + std::string(500, ')')),
              HasSubstr("expression nested too deeply"));
  EXPECT_THAT(ErrorOf("x'=" + std::string(500, '-') + "x"), HasSubstr("nested too deeply"));
  // ^ is left-associative: a chain of them is operations inside one another, (2^2)^2 ...
  std::string chain = "x'=x";
  for (int i = 0; i < 3000; ++i) chain += "^2";
  EXPECT_EQ(ErrorOf(chain),
            "t.ode:1:4003: expression nested too deeply: more than 2000 operations inside one "
            "another");
  chain = "x'=x";
  for (int i = 0; i < 1000; ++i) chain += "^2";
  EXPECT_NO_THROW(ImportText(chain));
}

// A flat sum is not nested, however long: it converts to the same flat sum.
TEST(OdeImport, ALongFlatSumIsNotNested) {
  std::string rhs = "-x";
  std::string expected = "-x";
  for (int i = 0; i < 20000; ++i) {
    rhs += i % 2 == 0 ? "+0*x" : "-a*x/b";
    expected += i % 2 == 0 ? " + 0*x" : " - a*x/b";
  }
  EXPECT_EQ(Translate(rhs), expected);
}

TEST(OdeImport, ModelNameIsChecked) {
  EXPECT_EQ(InputErrorMessage([] { ImportOde("x'=-x\n", "t.ode", "a b"); }),
            "invalid model name 'a b': use letters, digits, '-' and '_'");
  EXPECT_NO_THROW(ImportOde("x'=-x\n", "t.ode", "my-model_2"));
}

// ---- translation ----

TEST(OdeImport, ExpressionsKeepXppautsReading) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"a+b*c", "a + b*c"},
      {"(a+b)*c", "(a + b)*c"},
      {"a-(b-c)", "a - (b - c)"},
      {"a/(b*c)", "a/(b*c)"},
      {"-(a+b)/c", "-(a + b)/c"},
      {"-x^2", "-(x^2)"},  // unary minus and ^: parenthesized either way
      {"(-x)^2", "(-x)^2"},
      {"2^3^2", "(2^3)^2"},  // ^ is left-associative in XPPAUT
      {"a**b", "a^b"},
      {"x^-1", "x^(-1)"},
      {"a*-b", "a*(-b)"},
      {"+x", "x"},
      {".5*x+5.*a+1E-3", "0.5*x + 5.0*a + 1e-3"},
      {"ln(x)+log(x)+log10(x)", "log(x) + log(x) + log10(x)"},
      {"EXP(X)+Pi", "exp(x) + pi"},
      {"sqrt(a)+sin(x)+cos(x)+tan(x)+asin(x)+acos(x)+atan(x)",
       "sqrt(a) + sin(x) + cos(x) + tan(x) + asin(x) + acos(x) + atan(x)"},
      {"sinh(x)+cosh(x)+tanh(x)+atan2(x,a)", "sinh(x) + cosh(x) + tanh(x) + atan2(x, a)"},
      {"max(x,a)+min(x,b)+abs(x)", "max(x, a) + min(x, b) + abs(x)"},
      {"heav(x-a)*sign(x)", "heav(x - a)*sign(x)"},
      {"x>a&x<b|x>c", "x > a and x < b or x > c"},
      {"a&(b|c)", "a and (b or c)"},
      {"not(x>a)", "not (x > a)"},
      {"(x>a)>b", "(x > a) > b"},
      {"if(x>a)then(1)else(if(x<b)then(2)else(3))", "if x > a then 1 else if x < b then 2 else 3"},
      {"1+if(x>0)then(a)else(b)", "1 + (if x > 0 then a else b)"},
      {"if(if(x>0)then(a)else(b))then(1)else(2)", "if (if x > 0 then a else b) then 1 else 2"},
      {"max(if(x>0)then(a)else(b),c)", "max((if x > 0 then a else b), c)"},
      {"x-(1>0)", "x - (1 > 0)"},
      {"x-1>0", "x - (1 > 0)"},  // XPPAUT's comparisons bind tighter than arithmetic
      {"-x>a", "-(x > a)"},
  };
  for (const auto& [xpp, nsprc] : cases) {
    SCOPED_TRACE(xpp);
    EXPECT_EQ(Translate(xpp), nsprc);
  }
}

TEST(OdeImport, ComparisonInsideArithmeticIsNoted) {
  const OdeImport result = ImportText("x'=x-1>0\n");
  EXPECT_THAT(result.notes,
              Contains("t.ode:1:7: XPPAUT's comparisons bind tighter than arithmetic: this reads "
                       "as '(1 > 0)' inside '-' (add parentheses if not meant)"));
  EXPECT_THAT(ImportText("x'=x-(1>0)\n").notes, Not(Contains(HasSubstr("bind tighter"))));
}

TEST(OdeImport, StatementForms) {
  // Abbreviated keywords, dX/dt with blanks, comments, displayed comments, CRLF line ends.
  const OdeImport result = ImportText(
      "\" a comment XPPAUT shows in a window\r\n"
      "p a=1\r\n"
      "param b=2\r\n"
      "parameters c=3\r\n"
      "n k=4\r\n"
      "dx / dt = -a*x  # a trailing comment\r\n"
      "y' = b*x - c*y + k\r\n"
      "i x=1\r\n"
      "a z=x+y\r\n"
      "d\r\n"
      "this is not read\r\n");
  EXPECT_EQ(Equations(result),
            "k = 4\n"
            "z = x + y  # aux in XPPAUT: not written by nsprc\n"
            "x' = -a*x\n"
            "y' = b*x - c*y + k\n");
  EXPECT_EQ(States(result), (std::vector<State>{{"x", "1"}, {"y", "0"}}));
}

TEST(OdeImport, ParameterWithoutValueIsZero) {
  const OdeImport result = ImportText("par a\nx'=-a*x\n");
  EXPECT_EQ(ParameterValue(result, "a"), 0);
  EXPECT_THAT(result.notes,
              Contains("t.ode:1:5: parameter 'a' has no value: 0 (XPPAUT's default)"));
}

TEST(OdeImport, InitialValues) {
  // An expression of parameters; the phase surface is the state minus it.
  OdeImport result = ImportText("par v0=-60\nv'=-v\nv(0)=2*v0\n");
  EXPECT_EQ(States(result), (std::vector<State>{{"v", "2*v0"}}));
  EXPECT_EQ(Parse(result)["phase"]["surface"].value_or(std::string()), "v - (2*v0)");
  result = ImportText("par v0=-60\nv'=-v\nv(0)=V0\n");
  EXPECT_EQ(Parse(result)["phase"]["surface"].value_or(std::string()), "v - v0");
  // Found case-insensitively; the last of two is used.
  result = ImportText("x'=-x\ninit X=1\nx(0)=2\n");
  EXPECT_EQ(States(result), (std::vector<State>{{"x", "2"}}));
  EXPECT_THAT(result.notes, Contains("t.ode:3:1: second initial value for 'x' (the first is at "
                                     "line 2): this one is used"));
  // So for a second total, which was kept without a word.
  result = ImportText("x'=-x\n@ total=100, total=5\n");
  EXPECT_EQ(Parse(result)["t_end"].value_or(0.0), 5.0);
  EXPECT_THAT(result.notes,
              Contains("t.ode:2:20: second total (the first is at line 2): this one is used"));
}

TEST(OdeImport, OptionsAndIgnoredStatements) {
  const OdeImport result =
      ImportText("x'=-x\n@ total=1e3, dt=.1 maxstor=1000 # a comment\n@ meth=stiff\nonly x\n");
  EXPECT_EQ(Parse(result)["t_end"].value_or(0.0), 1000);
  EXPECT_THAT(result.notes, Contains("XPPAUT options ignored (nsprc sets its own numerics and "
                                     "plots): dt=.1, maxstor=1000, meth=stiff"));
  EXPECT_THAT(result.notes, Contains(StartsWith("t.ode:4:1: 'only' ignored")));
}

TEST(OdeImport, TomlStringsAreQuoted) {
  const OdeImport result = ImportOde("x'=-x\n", "dir/we\"ird\\name\xff.ode", "m");
  EXPECT_EQ(Parse(result)["title"].value_or(std::string()),
            "we\"ird\\name?.ode (imported from XPPAUT)");
}

// ---- robustness: any input converts or fails with a short, placed message ----

void ExpectConvertsOrRefuses(const std::string& text) {
  try {
    const OdeImport result = ImportOde(text, "fuzz.ode", "fuzz");
    try {
      (void)toml::parse(result.toml);
    } catch (const toml::parse_error& e) {
      ADD_FAILURE() << "not TOML: " << e.description() << "\ninput:\n" << text;
    }
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_THAT(message, ::testing::MatchesRegex("fuzz\\.ode:[0-9]+:[0-9]+: .*")) << text;
    EXPECT_LE(message.size(), 600u) << text;
  }
}

TEST(OdeImportRobustness, MutatedFixtures) {
  const std::vector<std::string> fixtures = {
      ReadFixture("fhn.ode"), ReadFixture("morris_lecar.ode"), ReadFixture("relay.ode"),
      ReadFixture("functions.ode"), ReadFixture("continued.ode")};
  const std::vector<std::string> pieces = {
      "(",  ")",    ",",    "=",     "'",     "\\\n",    "\n",     "#",      "@ ",  "-", "^",
      "**", "==",   "<=",   "&",     "|",     "if(",     ")then(", ")else(", "not", "t", "x",
      "v",  "f(",   "par ", "init ", "aux ",  "number ", "done",   "table ", "%",   "[", "!",
      "0=", "(0)=", "'=",   "/dt=",  "1e999", ".5",      "\"",     "\x80"};
  std::mt19937 random(20261216);
  for (int iteration = 0; iteration < 4000; ++iteration) {
    std::string text = fixtures[iteration % fixtures.size()];
    const int mutations = 1 + static_cast<int>(random() % 4);
    for (int m = 0; m < mutations && !text.empty(); ++m) {
      const size_t at = random() % text.size();
      switch (random() % 3) {
        case 0:
          text.erase(at, 1 + random() % 8);
          break;
        case 1:
          text.insert(at, pieces[random() % pieces.size()]);
          break;
        default:
          text[at] = static_cast<char>(random() % 256);
      }
    }
    ExpectConvertsOrRefuses(text);
  }
}

TEST(OdeImportRobustness, RandomBytes) {
  std::mt19937 random(7);
  const std::string alphabet = "xyvat01.e+-*/^(),='<>&|!# \n\\@%\"[";
  for (int iteration = 0; iteration < 2000; ++iteration) {
    std::string text;
    const size_t length = random() % 80;
    for (size_t i = 0; i < length; ++i) text += alphabet[random() % alphabet.size()];
    ExpectConvertsOrRefuses(text);
  }
}

}  // namespace
}  // namespace nsprc
