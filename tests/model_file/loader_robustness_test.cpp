// Inputs that once crashed, hung or misled the model-file loader, and others of their kind: each
// must end in a model or an InputError naming the file, quickly (well under a second each).

#include <gtest/gtest.h>
#include <pthread.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "nsprc/model/errors.h"
#include "nsprc/model_file/equation_parser.h"
#include "nsprc/model_file/expression_graph.h"
#include "nsprc/model_file/file_model.h"
#include "nsprc/model_file/tape.h"

namespace nsprc {
namespace {

const std::string kFile = "m.toml";

// A model file with states x and y, parameter a, the given equations, the phase x = 0 rising
// and `more` TOML (keys, then tables) before the parameters.
std::string ModelText(const std::string& equations, const std::string& more = "") {
  std::string text = "format = \"nsprc-model 1\"\nname = \"m\"\n";
  text += "state = [{ name = \"x\", init = 1 }, { name = \"y\", init = 0 }]\n";
  text += more;
  text += "\n[parameters]\na = 0.5\n\n";
  text += "[dynamics]\nequations = \"\"\"\n";
  text += equations;
  text += "\n\"\"\"\n\n[phase]\nsurface = \"x\"\n";
  return text;
}

// `first + op + first + op + ...`, `count` operands.
std::string Repeated(const std::string& operand, const std::string& op, int count) {
  std::string text = operand;
  for (int i = 1; i < count; ++i) {
    text += op;
    text += operand;
  }
  return text;
}

// Runs `work` on a thread with a small stack, so that a recursion as deep as the input is long
// overflows it even for inputs small enough to keep the test fast.
void OnSmallStack(std::function<void()> work) {
  pthread_attr_t attributes;
  pthread_attr_init(&attributes);
  pthread_attr_setstacksize(&attributes, 512 << 10);
  pthread_t thread;
  auto run = [](void* arg) -> void* {
    (*static_cast<std::function<void()>*>(arg))();
    return nullptr;
  };
  ASSERT_EQ(pthread_create(&thread, &attributes, run, &work), 0);
  pthread_join(thread, nullptr);
  pthread_attr_destroy(&attributes);
}

model_file::Syntax ParsedExpression(const std::string& text) {
  model_file::SourceText source;
  source.text = text;
  source.file = kFile;
  return model_file::ParseExpression(source);
}

// The InputError message of loading `text` ("" if it loads).
std::string RefusalOf(const std::string& text) {
  try {
    ModelFromText(text, kFile);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void ExpectRefused(const std::string& text, const std::string& part) {
  const std::string message = RefusalOf(text);
  EXPECT_EQ(message.rfind(kFile + ":", 0), 0u) << message;
  EXPECT_NE(message.find(part), std::string::npos) << message;
  EXPECT_LT(message.size(), 400u) << message;
}

// Whether `text` is well-formed UTF-8 (as far as the lengths of its sequences go).
bool IsUtf8(const std::string& text) {
  for (size_t i = 0; i < text.size();) {
    const auto lead = static_cast<unsigned char>(text[i]);
    const size_t length = lead < 0x80   ? 1
                          : lead >= 0xf0 ? 4
                          : lead >= 0xe0 ? 3
                          : lead >= 0xc0 ? 2
                                         : 0;
    if (length == 0 || i + length > text.size()) return false;
    for (size_t j = i + 1; j < i + length; ++j) {
      if ((static_cast<unsigned char>(text[j]) & 0xc0) != 0x80) return false;
    }
    i += length;
  }
  return true;
}

void ExpectLoads(const std::string& text) { EXPECT_EQ(RefusalOf(text), ""); }

}  // namespace

// A long cycle among definitions names only the definitions on it, and not all of them.
TEST(ModelFileRobustness, LongCycleMessageIsShort) {
  std::string equations = "x' = y\ny' = -d0 + e0\ne0 = 1\n";
  for (int i = 0; i < 150; ++i) {
    equations += 'd';  // appended: GCC 12 warns falsely on "d" + text
    equations += std::to_string(i);
    equations += " = d";
    equations += std::to_string((i + 1) % 150);
    equations += " + 1\n";
  }
  ExpectRefused(ModelText(equations),
                "cycle: d0 -> d1 -> d2 -> d3 -> (143 more) -> d147 -> d148 -> d149 -> d0");
}

TEST(ModelFileRobustness, CycleNamesOnlyItsDefinitions) {
  ExpectRefused(ModelText("x' = y\ny' = -p\np = q + 1\nq = r*2\nr = q - x"),
                "cycle: q -> r -> q");
}

// A long cycle of long names: nine names shown, each cut.
TEST(ModelFileRobustness, CycleOfLongNamesIsShort) {
  const std::string name(100, 'n');
  std::string equations = "x' = y\ny' = -" + name + "0\n";
  for (int i = 0; i < 20; ++i) {
    equations += name + std::to_string(i) + " = " + name + std::to_string((i + 1) % 20) + "\n";
  }
  const std::string message = RefusalOf(ModelText(equations));
  EXPECT_NE(message.find("cycle: nnnnn"), std::string::npos) << message;
  EXPECT_LT(message.size(), 300u) << message;  // room for a file name longer than this one's
}

// Parsing once copied a sum's left operand into every new node: quadratic in the terms.
TEST(ModelFileRobustness, LongSumParsesInLinearTime) {
  const model_file::Syntax sum = ParsedExpression(Repeated("x", " + ", 30000));
  EXPECT_EQ(sum.name, "+");
}

// A long sum is a tree as deep as it is long: releasing it recursively overflowed the stack.
TEST(ModelFileRobustness, LongSumIsReleasedWithoutRecursion) {
  OnSmallStack([] { EXPECT_EQ(ParsedExpression(Repeated("x", "+", 60000)).name, "+"); });
}

// Resolving a sum recursed once per term, so a sum of 2000 terms was "nested too deeply".
TEST(ModelFileRobustness, LongSumLoads) {
  ExpectLoads(ModelText("x' = " + Repeated("y", " + ", 20000) + "\ny' = -x"));
  ExpectLoads(ModelText("x' = y\ny' = -x" + Repeated(" - (x > 1)*x", "", 3000)));
}

// Functions calling functions 2000 deep overflowed the stack (under AddressSanitizer) before
// the nesting limit refused them.
TEST(ModelFileRobustness, DeepFunctionChainIsRefused) {
  std::string equations = "x' = y\ny' = -f1999(x)\nf0(u) = sin(u)\n";
  for (int i = 1; i < 2000; ++i) {
    equations += 'f';
    equations += std::to_string(i);
    equations += "(u) = sin(f";
    equations += std::to_string(i - 1);
    equations += "(u))\n";
  }
  ExpectRefused(ModelText(equations), "nest too deeply");
}

// The limit is in levels, each reference and each operation around it one: the message says so
// (the documented 500 read as 500 definitions, of which a chain of 249 was refused).
TEST(ModelFileRobustness, NestingLimitSaysWhatItCounts) {
  std::string equations = "x' = y\ny' = -d300\nd0 = x\n";
  for (int i = 1; i <= 300; ++i) {
    equations += 'd';
    equations += std::to_string(i);
    equations += " = d";
    equations += std::to_string(i - 1);
    equations += " + 1\n";
  }
  ExpectRefused(ModelText(equations), "nest too deeply here (more than 500 levels");
}

// "gK", appended apart: GCC 12 warns falsely (-Wrestrict) on "g" + string.
std::string FunctionName(int k) {
  std::string name = "g";
  name += std::to_string(k);
  return name;
}

// Functions that call another twice, nested: g25 is a tree of 2^25 calls but only 2 distinct
// ones per level (g(x), g(-x)). Inlining every call took 11 s, with max() no end.
TEST(ModelFileRobustness, NestedFunctionCallsAreInlinedOncePerArguments) {
  for (const std::string leaf : {"a*a", "max(a, 0)"}) {
    std::string equations = "x' = y\ny' = -x + 0.001*g40(x)\ng0(a) = " + leaf + "\n";
    for (int i = 1; i <= 40; ++i) {
      const std::string inner = FunctionName(i - 1);
      equations += FunctionName(i) + "(a) = " + inner + "(a) + " + inner + "(-a)\n";
    }
    ExpectLoads(ModelText(equations));
  }
}

// Where the calls differ (a + 1, 2*a), the expansion is exponential and bounded: refused at the
// outermost call, quickly.
TEST(ModelFileRobustness, ExponentialExpansionIsRefused) {
  std::string equations = "x' = y\ny' = -x + g40(x)\ng0(a) = a*a\n";
  for (int i = 1; i <= 40; ++i) {
    const std::string inner = FunctionName(i - 1);
    equations += FunctionName(i) + "(a) = " + inner + "(a + 1) + " + inner + "(2*a)\n";
  }
  ExpectRefused(ModelText(equations),
                "m.toml:11:11: the definitions and functions expand to more than 1000000 "
                "expression nodes here");
}

// A chain of definitions as deep as the nesting limit allows loads.
TEST(ModelFileRobustness, DefinitionChainLoads) {
  std::string equations = "x' = y\ny' = -d200\nd0 = x\n";
  for (int i = 1; i <= 200; ++i) {
    equations += 'd';
    equations += std::to_string(i);
    equations += " = d";
    equations += std::to_string(i - 1);
    equations += " + 1\n";
  }
  ExpectLoads(ModelText(equations));
}

// Every unused definition gets a note naming its place, each found by scanning the text from
// its start: quadratic in the length of the file.
TEST(ModelFileRobustness, ManyPlacesAreFoundQuickly) {
  std::string equations = "x' = y\ny' = -x\n";
  for (int i = 0; i < 20000; ++i) {
    equations += "  d";
    equations += std::to_string(i);
    equations += " = x\n";
  }
  const model_file::CompiledModel model = CompileModelText(ModelText(equations), kFile);
  ASSERT_EQ(model.notes.size(), 20000u);
  // The equations start on line 10: d0 is on line 12, d19999 on line 20011, both in column 3.
  std::vector<std::string> places;
  for (const std::string& note : model.notes) places.push_back(note.substr(0, note.find(": ")));
  EXPECT_NE(std::find(places.begin(), places.end(), "m.toml:12:3"), places.end());
  EXPECT_NE(std::find(places.begin(), places.end(), "m.toml:20011:3"), places.end());
}

// A tape visits only the nodes its outputs reach: a pass over the whole graph per surface was
// quadratic in the number of surfaces.
TEST(ModelFileRobustness, TapeOfASmallOutputInALargeGraphIsQuick) {
  model_file::Graph graph;
  const int x = graph.State(0);
  int sum = x;
  for (int i = 0; i < 100000; ++i) sum = graph.Binary(model_file::Op::kAdd, sum, x);
  const double state = 2.0;
  for (int k = 0; k < 5000; ++k) {
    const int g = graph.Binary(model_file::Op::kSub, x, graph.Const(k + 1.0));
    const model_file::Tape tape = model_file::Tape::Of(graph, {g, x});
    ASSERT_EQ(tape.code.size(), 3u);  // x, the constant, their difference
    double value[2];
    tape.Run<double>(DiscreteState{}, &state, nullptr, value);
    ASSERT_EQ(value[0], 2.0 - (k + 1));
    ASSERT_EQ(value[1], 2.0);
  }
}

// Each new surface is compared with every one before it: the number of surfaces is bounded so
// that no file takes minutes.
TEST(ModelFileRobustness, TooManySurfacesAreRefused) {
  std::string equations = "x' = y\ny' = -x";
  for (int k = 0; k < 10001; ++k) {
    equations += " + (x > ";
    equations += std::to_string(k);
    equations += ')';
  }
  ExpectRefused(ModelText(equations), "more than 10000 switching surfaces");
}

// Choices of choices: e{i}_{u} is, by the value of choice ch{i}, one of the six e{i-1}_*, so the
// surface e8_0 = 1 is a graph of 55 nodes but a tree of 6^9 leaves. Printing its function
// (`nsprc check`) took time exponential in the depth.
TEST(ModelFileRobustness, SharedNodesPrintQuickly) {
  constexpr int kLevels = 9;
  constexpr int kValues = 6;
  std::string choices;
  for (int i = 0; i < kLevels; ++i) {
    const std::string level = std::to_string(i);
    choices += "[choices.ch" + level + "]\n";
    choices += "values = [\"v0\", \"v1\", \"v2\", \"v3\", \"v4\", \"v5\"]\n";
    for (int v = 0; v < kValues; ++v) {
      choices += "equations.v" + std::to_string(v) + " = \"";
      for (int u = 0; u < kValues; ++u) {
        // e{i}_{u} = e{i-1}_{(u+v)%6}, or x*{(u+v)%6 + 2} at the bottom (appended: GCC 12 warns
        // falsely on "e" + text)
        const int from = (u + v) % kValues;
        choices += 'e';
        choices += level;
        choices += '_';
        choices += std::to_string(u);
        choices += i == 0 ? " = x*" : " = e";
        choices += std::to_string(i == 0 ? from + 2 : i - 1);
        if (i > 0) choices += '_';
        if (i > 0) choices += std::to_string(from);
        choices += "\\n";
      }
      choices += "\"\n";
    }
  }
  const model_file::CompiledModel model = CompileModelText(
      ModelText("x' = y\ny' = -x + heav(e" + std::to_string(kLevels - 1) + "_0 - 1)", choices),
      kFile);
  ASSERT_EQ(model.surface_functions.size(), 2u);  // heav's and the phase's
  EXPECT_LE(model.surface_functions[0].size(), 160u);
  EXPECT_EQ(model.surface_functions[0].rfind("(ch8: v0 -> (ch7: v0 -> ", 0), 0u)
      << model.surface_functions[0];
}

// Suggestions for an unknown name compared it with every known name by edit distance, whose
// cost is the product of the lengths: names of thousands of characters took seconds.
TEST(ModelFileRobustness, LongUnknownNamesAreRefusedQuickly) {
  const std::string name(20000, 'q');
  std::string equations = "x' = y + " + name + "1 + " + name + "2\ny' = -" + name + "3\n";
  equations += name + "1 = x\n";
  equations += name + "2 = x\n";
  ExpectRefused(ModelText(equations), "unknown name 'qqqq");
  // Short names still get suggestions.
  ExpectRefused(ModelText("x' = y\ny' = -x + aa*2"), "unknown name 'aa' (did you mean 'a'?)");
}

// Names from TOML keys and strings may be any UTF-8; comparing them for suggestions passed
// negative chars to std::tolower, which is undefined.
TEST(ModelFileRobustness, NonAsciiNamesAreComparedSafely) {
  std::string text =
      ModelText("x' = y\ny' = -x", "walls = [{ name = \"\u00e9t\u00e9\", c = \"1 - x\" }]\n");
  text.replace(text.find("surface = \"x\""), 13, "liftoff = \"\u00e9t\u00e0\"");
  ExpectRefused(text, "is not a wall (did you mean '\u00e9t\u00e9'?)");
}

// a^b with a constant base: the derivative of log a (empty, a constant's) was added to that of
// b (one per state) unevaluated, which Eigen does not resize: an assertion, or a read out of
// bounds without assertions.
TEST(ModelFileRobustness, PowerOfAConstantHasItsDerivative) {
  const auto model = ModelFromText(ModelText("x' = 2^x + x^y\ny' = y^2^x"), kFile);
  const double x[2] = {1.5, 0.5};
  const DiscreteState d = model->DiscreteAt(Eigen::Map<const Vector>(x, 2));
  double jacobian[4];
  model->FreeJacobian(d, x, jacobian);  // column-major
  EXPECT_NEAR(jacobian[0], std::log(2.0) * std::pow(2.0, 1.5) + 0.5 * std::pow(1.5, -0.5), 1e-12);
  EXPECT_NEAR(jacobian[2], std::log(1.5) * std::pow(1.5, 0.5), 1e-12);
  const double e = std::pow(2.0, 1.5);  // y^(2^x) = exp(2^x log y)
  EXPECT_NEAR(jacobian[1], std::pow(0.5, e) * std::log(0.5) * std::log(2.0) * e, 1e-12);
  EXPECT_NEAR(jacobian[3], e * std::pow(0.5, e - 1), 1e-12);
}

// A choice named as a state or parameter passed the reader and failed the model's own
// consistency check with a std::logic_error.
TEST(ModelFileRobustness, ChoiceNamedAsAParameterIsRefused) {
  const std::string choice =
      "[choices.NAME]\nvalues = [\"p\", \"q\"]\nequations.p = \"z = 1\"\nequations.q = \"z = 2\"\n";
  for (const char* name : {"a", "x"}) {
    std::string more = choice;
    more.replace(more.find("NAME"), 4, name);
    ExpectRefused(ModelText("x' = y + z\ny' = -x", more), "has the name of a state or parameter");
  }
}

// A value listed twice in a choice made --set NAME=VALUE ambiguous.
TEST(ModelFileRobustness, ChoiceValueListedTwiceIsRefused) {
  ExpectRefused(ModelText("x' = y + z\ny' = -x",
                          "[choices.k]\nvalues = [\"p\", \"p\"]\nequations.p = \"z = 1\"\n"),
                "value 'p' is listed twice");
}

// A file's walls are bounded as its surfaces are. (More than 64 once failed the model's
// consistency check with a std::logic_error: a sliding set was a 64-bit mask.)
TEST(ModelFileRobustness, MoreThanAThousandWallsAreRefused) {
  const auto walls = [](int count) {
    std::string text = "walls = [";
    for (int j = 0; j < count; ++j) {
      text += j == 0 ? "{ name = \"w" : ", { name = \"w";
      text += std::to_string(j);
      text += "\", c = \"";
      text += std::to_string(j + 2);
      text += " - x\" }";
    }
    return text + "]\n";
  };
  ExpectRefused(ModelText("x' = y\ny' = -x", walls(1001)), "at most 1000 walls");
  ExpectLoads(ModelText("x' = y\ny' = -x", walls(1000)));
  ExpectLoads(ModelText("x' = y\ny' = -x", walls(65)));
}

// An unexpected character beyond ASCII was quoted by its first byte alone, which is not text.
TEST(ModelFileRobustness, UnexpectedCharactersAreQuotedWhole) {
  ExpectRefused(ModelText("x' = y + \u00e9\ny' = -x"), "unexpected character '\u00e9'");
  ExpectRefused(ModelText("x' = y + \u20ac\ny' = -x"), "unexpected character '\u20ac'");
  std::string text = ModelText("x' = y\ny' = -x");
  text.replace(text.find("surface = \"x\""), 13, "surface = \"x\\u0001\"");
  ExpectRefused(text, "unexpected character U+0001");
}

// A name beyond ASCII (a Greek letter) is refused saying what a name may be made of, wherever it
// is: a state's name, a parameter's (a bare TOML key, or quoted), or in the equations.
TEST(ModelFileRobustness, NamesBeyondAsciiSayWhatANameIs) {
  std::string text = ModelText("x' = y\ny' = -x");
  text.replace(text.find("name = \"y\""), 10, "name = \"\u03b1\"");
  ExpectRefused(text, ":3:45: '\u03b1' is not a name (ASCII letters, digits and _");
  text = ModelText("x' = y\ny' = -x");
  text.replace(text.find("a = 0.5"), 1, "\u03b2");
  ExpectRefused(text, ":6:1: ");
  ExpectRefused(text, "saw '\u03b2' (names are ASCII letters, digits and _)");
  text.replace(text.find("\u03b2"), 2, "\"\u03b2\"");
  ExpectRefused(text, ":6:7: '\u03b2' is not a name (ASCII letters, digits and _");
  ExpectRefused(ModelText("x' = y*\u03b3\ny' = -x"),
                ":10:8: unexpected character '\u03b3' (names are ASCII letters, digits and _)");
}

// A surface split by outer ones is named after them; names that contained their outer ones in
// full grew with every level, to 5 KB each on this chain of ten, and comparing them to keep
// names unique took seconds for a few thousand surfaces.
TEST(ModelFileRobustness, NamesOfSplitSurfacesStayShort) {
  std::string equations = "x' = y\ny' = -s9\ns0 = x\n";
  for (int i = 1; i < 10; ++i) {
    equations += 's';
    equations += std::to_string(i);
    equations += " = abs(s";
    equations += std::to_string(i - 1);
    equations += " - ";
    equations += std::to_string(i);
    equations += ")\n";
  }
  const model_file::CompiledModel model = CompileModelText(ModelText(equations), kFile);
  ASSERT_GE(model.spec.surfaces.size(), 500u);
  for (const SurfaceInfo& surface : model.spec.surfaces) EXPECT_LT(surface.name.size(), 600u);
}

// A choice's values creating one surface each are merged into one surface; when a value's
// surface came from a definition it used (z = w), that definition still read the dropped
// surface: out of bounds, or another surface's side.
TEST(ModelFileRobustness, DefinitionsUsedByAChoiceKeepTheirSurfaces) {
  std::string text = ModelText("w = sign(y)\nx' = y + z\ny' = -x + w",
                               "walls = [{ name = \"wall\", c = \"1 - x\" }]\n"
                               "[choices.k]\nvalues = [\"p\", \"q\"]\n"
                               "equations.p = \"z = sign(x)\"\nequations.q = \"z = w\"\n");
  text.replace(text.find("surface = \"x\""), 13, "liftoff = \"wall\"");
  auto model = ModelFromText(text, kFile);
  ASSERT_EQ(model->num_surfaces(), 2);
  const double x[2] = {1.0, -0.5};
  for (const char* value : {"p", "q"}) {
    model->SetChoice("k", value);
    const DiscreteState d = model->DiscreteAt(Eigen::Map<const Vector>(x, 2));
    double f[2];
    model->FreeField(d, x, f);
    EXPECT_EQ(f[0], value[0] == 'p' ? -0.5 + 1 : -0.5 - 1) << value;
    EXPECT_EQ(f[1], -1.0 - 1) << value;
  }
}

// The initial state is computed from the parameters without the choices: an initial value
// that depended on a choice read the choice of an empty discrete state, out of bounds.
TEST(ModelFileRobustness, InitialValueDependingOnAChoiceIsRefused) {
  std::string text = ModelText("x' = y\ny' = -x",
                               "[choices.k]\nvalues = [\"p\", \"q\"]\n"
                               "equations.p = \"z = a\"\nequations.q = \"z = 2*a\"\n");
  text.replace(text.find("init = 1"), 8, "init = \"z + 1\"");
  ExpectRefused(text, "the initial value of 'x' depends on a choice");
}

// toml++ quotes a redefined key in its message, which then was as long as the key.
TEST(ModelFileRobustness, TomlErrorsAreShort) {
  std::string key = "\"kkk";  // quoted, then characters beyond ASCII where the message is cut
  for (int i = 0; i < 500; ++i) key += "\u00e9";
  key += '"';
  const std::string message = RefusalOf("[" + key + "]\na = 1\n[" + key + "]\nb = 2\n");
  EXPECT_EQ(message.rfind(kFile + ":3:1: ", 0), 0u) << message;
  EXPECT_NE(message.find("kkk\u00e9\u00e9"), std::string::npos) << message;
  EXPECT_TRUE(IsUtf8(message)) << message;  // not cut inside a character
  EXPECT_LT(message.size(), 400u) << message;
}

// Three suggestions of long names, quoted in a message that has much to say already, made it
// longer than 400 characters.
TEST(ModelFileRobustness, SuggestionsOfLongNamesAreShort) {
  const std::string name(80, 'q');
  std::string equations = "x' = y + " + name + "1 + " + name + "2 + " + name + "3\ny' = -x\n";
  for (const char* i : {"1", "2", "3"}) equations += name + i + " = x > " + i + "\n";
  const std::string doc = "[surfaces]\n" + std::string(64, 'q') + " = \"doc\"\n";
  ExpectRefused(ModelText(equations, doc), "is not a surface's name");
  // 300 leaves room for a file name longer than this one's.
  EXPECT_LT(RefusalOf(ModelText(equations, doc)).size(), 300u);
  // Names of a usual length still get suggestions.
  ExpectRefused(ModelText("up = x > 1\nx' = y + up\ny' = -x", "[surfaces]\nupp = \"doc\"\n"),
                "'upp' is not a surface's name (did you mean 'up'?)");
}

// An empty liftoff read as no liftoff, and the phase as an empty surface expression, whose
// error named no file.
TEST(ModelFileRobustness, EmptyLiftoffIsRefused) {
  std::string text = ModelText("x' = y\ny' = -x", "walls = [{ name = \"\", c = \"1 - x\" }]\n");
  text.replace(text.find("surface = \"x\""), 13, "liftoff = \"\"");
  ExpectRefused(text, "liftoff must name a wall");
}

// Renaming surface 9 in a node after renaming surface 1 in it: the memo tags of the two renames
// were the same (a shift overflowed), so the second returned the first's result.
TEST(ModelFileRobustness, RenamesOfDifferentSurfacesAreNotConfused) {
  using model_file::Op;
  model_file::Graph graph;
  const int x = graph.State(0);
  const int y = graph.State(1);
  const int both = graph.Binary(Op::kAdd, graph.Side(1, +1, x, y), graph.Side(9, +1, x, y));
  const int expected1 = graph.Binary(Op::kAdd, graph.Side(0, +1, x, y), graph.Side(9, +1, x, y));
  const int expected9 = graph.Binary(Op::kAdd, graph.Side(1, +1, x, y), graph.Side(0, +1, x, y));
  EXPECT_EQ(graph.RenameSurface(both, 1, 0), expected1);
  EXPECT_EQ(graph.RenameSurface(both, 9, 0), expected9);
}

}  // namespace nsprc
