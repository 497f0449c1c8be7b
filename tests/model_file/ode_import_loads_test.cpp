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

}  // namespace
}  // namespace nsprc
