#pragma once

// A built-in model with its stable cycle and adjoint iPRC, as most prc tests start.

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "models/registry.h"
#include "nsprc/prc/adjoint_iprc.h"

namespace nsprc::testing {

struct ComputedCycle {
  std::unique_ptr<HybridModel> model;
  LimitCycle cycle;
  Iprc iprc;  // empty if phases was 0 or the cycle failed
};

// The cycle from the model's initial state (a failure is a test failure) and, if it is ok and
// `phases` > 0, its iPRC at that many phases.
inline ComputedCycle ComputeCycle(const std::string& name, int phases = IprcOptions{}.phases) {
  ComputedCycle c;
  c.model = MakeBuiltinModel(name);
  c.cycle = FindLimitCycle(*c.model, c.model->InitialState());
  EXPECT_TRUE(c.cycle.ok()) << c.cycle.message;
  if (c.cycle.ok() && phases > 0) {
    IprcOptions options;
    options.phases = phases;
    c.iprc = ComputeIprc(*c.model, c.cycle, options);
    EXPECT_TRUE(c.iprc.ok()) << c.iprc.message;
  }
  return c;
}

}  // namespace nsprc::testing
