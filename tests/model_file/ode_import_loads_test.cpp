// Every converted XPPAUT fixture is a model file the loader accepts, and the oscillators among
// them have a cycle that nsprc finds: the importer's output is a working model, not just TOML.

#include <gtest/gtest.h>

#include <cmath>

#include <fstream>
#include <iterator>
#include <string>

#include "nsprc/model_file/file_model.h"
#include "nsprc/model_file/ode_import.h"
#include "nsprc/orbit/limit_cycle.h"
#include "test_util.h"

namespace nsprc {
namespace {

std::unique_ptr<HybridModel> Converted(const std::string& name) {
  std::ifstream in(std::string(NSPRC_ODE_DIR) + "/" + name, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string model_name = name.substr(0, name.find('.'));
  return ModelFromText(ImportOde(text, name, model_name).toml, model_name + ".toml");
}

TEST(OdeImportLoads, EveryFixtureIsAModel) {
  for (const char* name : {"continued.ode", "fhn.ode", "functions.ode", "lif.ode",
                           "missing_init.ode", "morris_lecar.ode", "relay.ode"}) {
    SCOPED_TRACE(name);
    EXPECT_NO_THROW(Converted(name));
  }
}

// The relay oscillator's sign and heav become jump surfaces; its cycle is found.
TEST(OdeImportLoads, RelayHasItsSurfacesAndCycle) {
  const auto model = Converted("relay.ode");
  EXPECT_GE(model->num_surfaces(), 2);
  const LimitCycle cycle = FindLimitCycle(*model, model->InitialState());
  EXPECT_TRUE(cycle.ok()) << cycle.message;
}

// XPPAUT's integrate-and-fire, its spike a global flag: the period ln((i - vr)/(i - vth)) = ln 3.
TEST(OdeImportLoads, IntegrateAndFireResetsAtItsGlobalFlag) {
  const auto model = Converted("lif.ode");
  const LimitCycle cycle = FindLimitCycle(*model, model->InitialState());
  ASSERT_TRUE(cycle.ok()) << cycle.message;
  EXPECT_NEAR(cycle.period, std::log(3.0), 1e-8);
  EXPECT_TRUE(cycle.trajectory.events.back().IsReset());
}

TEST(OdeImportLoads, FitzHughNagumoHasACycle) {
  const auto model = Converted("fhn.ode");
  const LimitCycle cycle = FindLimitCycle(*model, model->InitialState());
  EXPECT_TRUE(cycle.ok()) << cycle.message;
}

// XPPAUT's &, | and not are logical. Of parameters they read nonzero as true (not(0.5) = 0, where
// arithmetic gave 0.5); of a state's value they would need a surface where it is 0, and are
// refused at their statement.
TEST(OdeImportLoads, LogicalOperatorsReadTruthValues) {
  const std::string logic = "par a=0.5\nx1'=1\nx2'=(x1>0) & 1\nx4'=not(a)\n";
  const auto model = ModelFromText(ImportOde(logic + "init x1=1\ndone\n", "l.ode", "l").toml,
                                   "l.toml");
  const Vector x = model->InitialState();
  Vector f(x.size());
  model->FreeField(model->DiscreteAt(x), x.data(), f.data());
  EXPECT_EQ(f[1], 1.0);
  EXPECT_EQ(f[2], 0.0);
  const OdeImport import = ImportOde(logic + "x5'=a & x1\ninit x1=1\ndone\n", "l.ode", "l");
  const std::string message =
      testing::InputErrorMessage([&] { ModelFromText(import.toml, "l.toml"); });
  EXPECT_EQ(AtOdeStatement(import, "l.toml", message).substr(0, 8), "l.ode:5:") << message;
}

}  // namespace
}  // namespace nsprc
