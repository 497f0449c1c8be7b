// Network files: the composite model is its instances' fields plus the coupling terms, state by
// state; instances keep their own settings; every mistake is an InputError at file:line:column.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "nsprc/model/network.h"
#include "nsprc/model_file/file_model.h"
#include "nsprc/sim/simulate.h"
#include "test_util.h"

namespace nsprc {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;
using testing::InputErrorMessage;

// Two Stuart-Landau oscillators a and b (b faster), and `couplings` after them.
std::string Network(const std::string& couplings, const std::string& extra = "") {
  return "format = \"nsprc-network 1\"\n"
         "name = \"pair\"\n" + extra +
         "[instances.a]\n"
         "model = \"stuart-landau\"\n"
         "[instances.b]\n"
         "model = \"stuart-landau\"\n"
         "parameters = { w = 2.5 }\n"
         "init = { x = 0.8, y = \"b/10\" }\n"
         "[parameters]\n"
         "k = { value = 0.3, doc = \"strength\" }\n" +
         couplings;
}

const char* kDiffusive =
    "[[coupling]]\n"
    "name = \"a_to_b\"\n"
    "target = \"b.x\"\n"
    "term = \"k*(a.x - b.x)\"\n"
    "[[coupling]]\n"
    "name = \"b_to_a\"\n"
    "target = \"a.y\"\n"
    "term = \"k*b.w*b.y*heav(b.x)\"\n";

std::unique_ptr<HybridModel> Load(const std::string& text) {
  return ModelFromNetwork(CompileNetworkText(text, "net.toml"));
}

std::string ErrorOf(const std::string& text) {
  return InputErrorMessage([&] { CompileNetworkText(text, "net.toml"); });
}

TEST(NetworkFile, NamesAreThoseOfTheInstancesPrefixed) {
  const auto m = Load(Network(kDiffusive));
  const ModelSpec& s = m->spec();
  ASSERT_EQ(m->num_states(), 4);
  EXPECT_EQ(s.states[0].name, "a.x");
  EXPECT_EQ(s.states[3].name, "b.y");
  EXPECT_EQ(m->parameter("b.w"), 2.5);
  EXPECT_EQ(m->parameter("a.w"), 2.0);
  EXPECT_EQ(m->parameter("k"), 0.3);
  EXPECT_EQ(m->parameter(kCouplingScale), 1.0);
  // The initial state: b's own, with its expression of b's parameters.
  const Vector x0 = m->InitialState();
  EXPECT_EQ(x0[2], 0.8);
  EXPECT_DOUBLE_EQ(x0[3], 0.1);
  ASSERT_NE(m->network(), nullptr);
  EXPECT_EQ(m->network()->couplings().size(), 2u);
  EXPECT_EQ(m->network()->couplings()[1].driven, 0);
  EXPECT_EQ(m->network()->couplings()[1].driver, 1);
}

// F_network(x) = (F_a(x_a), F_b(x_b)) + the terms, at random states on both sides of heav(b.x).
TEST(NetworkFile, FieldIsTheInstancesFieldsPlusTheCouplingTerms) {
  const auto m = Load(Network(kDiffusive));
  const auto a = m->network()->Alone(0, *m);
  const auto b = m->network()->Alone(1, *m);
  EXPECT_EQ(b->parameter("w"), 2.5);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int trial = 0; trial < 20; ++trial) {
    Vector x(4);
    for (int i = 0; i < 4; ++i) x[i] = u(random);
    Vector f(4), fa(2), fb(2);
    m->FreeField(m->DiscreteAt(x), x.data(), f.data());
    const Vector xa = x.head(2), xb = x.tail(2);
    a->FreeField(a->DiscreteAt(xa), xa.data(), fa.data());
    b->FreeField(b->DiscreteAt(xb), xb.data(), fb.data());
    const double heav = x[2] >= 0 ? 1.0 : 0.0;
    // Exact: the same operations on the same numbers.
    EXPECT_NEAR(f[0], fa[0], 1e-14);
    EXPECT_NEAR(f[1], fa[1] + 0.3 * 2.5 * x[3] * heav, 1e-14);
    EXPECT_NEAR(f[2], fb[0] + 0.3 * (x[0] - x[2]), 1e-14);
    EXPECT_NEAR(f[3], fb[1], 1e-14);
  }
}

TEST(NetworkFile, CouplingScaleMultipliesEveryTerm) {
  auto m = Load(Network(kDiffusive));
  Vector x(4);
  x << 0.3, -0.2, 0.5, 0.4;
  Vector f1(4), f0(4);
  m->FreeField(m->DiscreteAt(x), x.data(), f1.data());
  m->SetParameter(kCouplingScale, 0.0);
  m->FreeField(m->DiscreteAt(x), x.data(), f0.data());
  EXPECT_NEAR(f1[2] - f0[2], 0.3 * (0.3 - 0.5), 1e-15);
  EXPECT_NEAR(f1[1] - f0[1], 0.3 * 2.5 * 0.4, 1e-15);
}

TEST(NetworkFile, TermsMayUseNetworkDefinitionsAndInstanceFunctionsAndDefinitions) {
  const auto m = Load(Network("[[coupling]]\nname = \"c\"\ntarget = \"b.y\"\n"
                              "term = \"gain * a.r2 * clip(a.x, lo, 1)\"\n",
                              "definitions = \"\"\"\nlo = -k\ngain = 2*k\n\"\"\"\n"));
  Vector x(4);
  x << 0.6, 0.8, 0.0, 0.0;
  Vector f(4), fb(2);
  m->FreeField(m->DiscreteAt(x), x.data(), f.data());
  const auto b = m->network()->Alone(1, *m);
  const Vector xb = x.tail(2);
  b->FreeField(b->DiscreteAt(xb), xb.data(), fb.data());
  EXPECT_NEAR(f[3] - fb[1], 0.6 * 1.0 * 0.6, 1e-14);  // gain 0.6, r2 = 1, clip(0.6, -0.3, 1)
  // clip's two kinks are the network's surfaces, and the term's.
  EXPECT_EQ(m->network()->couplings()[0].surfaces.size(), 2u);
}

TEST(NetworkFile, ChoicesAndParametersAreSetPerInstance) {
  const std::string text =
      "format = \"nsprc-network 1\"\nname = \"two-hips\"\n"
      "[instances.left]\nmodel = \"sns-hip\"\nchoices = { friction = \"omega\" }\n"
      "[instances.right]\nmodel = \"sns-hip\"\nparameters = { gfb = 0.2 }\n"
      "[[coupling]]\nname = \"c\"\ntarget = \"right.U1\"\nterm = \"0.01*(left.U1 - right.U1)\"\n";
  const auto m = Load(text);
  EXPECT_EQ(m->choice("left.friction"), "omega");
  EXPECT_EQ(m->choice("right.friction"), "theta");
  EXPECT_EQ(m->parameter("right.gfb"), 0.2);
  EXPECT_EQ(m->network()->Alone(0, *m)->choice("friction"), "omega");
  // Walls and surfaces come with their instance's prefix.
  EXPECT_EQ(m->spec().walls[0].name, "left.I <= I_max");
  EXPECT_EQ(m->spec().walls.size(), 4u);
  EXPECT_EQ(m->spec().surfaces[m->spec().phase_reference.surface].name.rfind("left.", 0), 0u);
}

TEST(NetworkFile, MistakesNameTheirPlace) {
  EXPECT_THAT(ErrorOf(Network("[[coupling]]\nname = \"c\"\ntarget = \"c.x\"\nterm = \"a.x\"\n")),
              HasSubstr("net.toml:13:11: coupling 'c': target 'c.x' is not an instance's state"));
  EXPECT_THAT(ErrorOf(Network("[[coupling]]\nname = \"c\"\ntarget = \"b.x\"\nterm = \"a.xx\"\n")),
              HasSubstr("net.toml:14:9: unknown name 'a.xx' (did you mean 'a.x'?)"));
  EXPECT_THAT(ErrorOf(Network("[[coupling]]\nname = \"c\"\ntarget = \"b.x\"\nterm = \"q.x\"\n")),
              HasSubstr("unknown instance 'q' in 'q.x'"));
  EXPECT_THAT(ErrorOf(Network("[[coupling]]\nname = \"c\"\ntarget = \"b.x\"\nterm = \"k*b.y\"\n")),
              HasSubstr("reads no state of an instance other than 'b'"));
  EXPECT_THAT(ErrorOf(Network("[[coupling]]\nname = \"c\"\ntarget = \"b.x\"\nterm = \"0*(a.x - b.x)\"\n")),
              HasSubstr("its target's: it names 'a''s states, but its value does not depend on "
                        "them (a factor of zero?)"));
  // A function is suggested from the functions, not from the states it resembles.
  EXPECT_THAT(ErrorOf(Network("[[coupling]]\nname = \"c\"\ntarget = \"b.x\"\nterm = \"a.w(b.x)\"\n")),
              AllOf(HasSubstr("unknown function 'a.w'"), Not(HasSubstr("did you mean"))));
  EXPECT_THAT(ErrorOf(Network("[[coupling]]\nname = \"c\"\ntarget = \"b.x\"\nterm = \"x\"\n")),
              HasSubstr("unknown name 'x'"));
  EXPECT_THAT(ErrorOf(Network("", "[plot]\npanels = [[\"a.x\", \"a.zz\"]]\n")),
              HasSubstr("'a.zz' is not a state (INSTANCE.STATE)"));
  EXPECT_THAT(ErrorOf(Network("", "definitions = \"a.x' = 1\"\n")),
              HasSubstr("a network's definitions cannot have equations"));
  EXPECT_THAT(ErrorOf(Network("", "definitions = \"p.q = 1\"\n")),
              HasSubstr("a name with a dot reads an instance"));
  EXPECT_THAT(ErrorOf("format = \"nsprc-network 1\"\nname = \"n\"\n[instances.a]\n"
                      "model = \"stuart-landau\"\nparameters = { ww = 1 }\n"),
              HasSubstr("net.toml:5:16: 'ww' is not a parameter of 'stuart-landau' (did you mean 'w'?)"));
  EXPECT_THAT(ErrorOf("format = \"nsprc-network 1\"\nname = \"n\"\n[instances.a]\n"
                      "model = \"no-such-model\"\n"),
              HasSubstr("net.toml:4:9: instance 'a': unknown model 'no-such-model'"));
  EXPECT_THAT(ErrorOf("format = \"nsprc-network 1\"\nname = \"n\"\n[instances.a]\n"
                      "model = \"missing.toml\"\n"),
              HasSubstr("model file 'missing.toml' does not exist"));
  EXPECT_THAT(ErrorOf("format = \"nsprc-network 1\"\nname = \"n\"\n[instances.a]\n"
                      "model = \"sns-hip\"\nchoices = { friction = \"up\" }\n"),
              HasSubstr("choice 'friction' is one of theta, omega"));
  EXPECT_THAT(ErrorOf(Network("", "[phase]\ninstance = \"c\"\n")),
              HasSubstr("'c' is not an instance"));
  // The network's own parameter, which it adds: an input error, not a clash found later.
  EXPECT_THAT(ErrorOf(Network("coupling_scale = 2\n")),
              HasSubstr("net.toml:11:1: 'coupling_scale' is already defined"));
  EXPECT_THAT(ErrorOf(Network("", "definitions = \"coupling_scale = 2\"\n")),
              HasSubstr("net.toml:3:16: 'coupling_scale' is already defined"));
  // As in a model file: a name the equations read as itself, a run length beyond the bounds, a
  // number that is not finite.
  EXPECT_EQ(ErrorOf(Network("pi = 3\n")), "net.toml:11:1: 'pi' is predefined");
  EXPECT_THAT(ErrorOf(Network("", "t_end = 1e308\n")),
              HasSubstr("net.toml:3:9: t_end = 1e+308 is beyond 1e+12"));
  std::string nan_init = Network("");
  nan_init.replace(nan_init.find("x = 0.8"), 7, "x = nan");
  EXPECT_EQ(ErrorOf(nan_init), "net.toml:8:14: the initial value of 'x' is not finite");
}

TEST(NetworkFile, AModelFileIsNotANetworkAndBackAgain) {
  EXPECT_THAT(InputErrorMessage([] { CompileModelText(Network(kDiffusive), "net.toml"); }),
              HasSubstr("format must be \"nsprc-model 1\""));
  // A single model shows no network.
  EXPECT_EQ(ModelFromText("format = \"nsprc-model 1\"\nname = \"m\"\nstate = [{ name = \"x\" }]\n"
                          "[dynamics]\nequations = \"x' = -x\"\n[phase]\nsurface = \"x\"\n",
                          "m.toml")
                ->network(),
            nullptr);
}

// More than 64 walls (a chain of 33 joints has 66): the last instance, started elsewhere than
// the others, lands on, slides along and lifts off its walls as it does alone.
TEST(NetworkFile, InstancesBeyondTheSixtyFourthWallSlideAsTheyDoAlone) {
  constexpr int kInstances = 17;  // 4 walls each: 68
  std::string text = "format = \"nsprc-network 1\"\nname = \"walls\"\n";
  for (int i = 1; i <= kInstances; ++i) {
    text += "[instances.s" + std::to_string(i) + "]\nmodel = \"square-walls\"\n";
  }
  text += "init = { x = 0.3, y = -0.2 }\n";  // the last one's
  const auto network = Load(text);
  ASSERT_EQ(network->num_walls(), 4 * kInstances);
  const auto alone = network->network()->Alone(kInstances - 1, *network);
  const double t_end = 3 * alone->spec().default_t_end;
  const SimulationResult together = Simulate(*network, network->InitialState(), 0.0, t_end);
  const SimulationResult own = Simulate(*alone, alone->InitialState(), 0.0, t_end);
  ASSERT_TRUE(together.ok()) << together.message;
  ASSERT_TRUE(own.ok()) << own.message;
  int slid = 0;
  for (const Segment& s : together.trajectory.segments) {
    for (int j = 4 * (kInstances - 1); j < 4 * kInstances; ++j) slid += s.discrete.Sliding(j);
  }
  EXPECT_GE(slid, 4);  // each of its walls, at least once
  const Vector last = together.final_state.tail(2);
  // The composite's steps are not the instance's: over three runs the first instance, whose
  // walls are the first four, differs from its own run by 1.1e-7 too.
  EXPECT_LT((last - own.final_state).norm(), 1e-6);
}

}  // namespace
}  // namespace nsprc
