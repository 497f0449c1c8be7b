#pragma once

#include "nsprc/api/run_record.h"
#include "nsprc/prc/adjoint_iprc.h"

namespace nsprc {

// nsprc iprc: the limit cycle, then its iPRC by the adjoint method.
struct IprcRunOptions {
  Accuracy accuracy;  // of the cycle and of the adjoint sweep
  IprcOptions iprc;   // its accuracy is set from `accuracy`

  template <class Self, class Visitor>
  static void Fields(Self& self, Visitor& visit) {
    Accuracy::Fields(self.accuracy, visit);
    IprcOptions::Fields(self.iprc, visit);
  }
};

struct IprcRun : RunRecord {
  IprcRunOptions options;
  LimitCycle cycle;
  Iprc iprc;  // empty unless the cycle is ok

  std::string BriefReport() const override;

 protected:
  const LimitCycle* StartingCycle() const override { return &cycle; }
  std::string ResultsReport() const override;
};

// Writes iprc.csv, summary.json and the plot (summary.json only without a cycle).
IprcRun RunIprc(const HybridModel& model, const IprcRunOptions& options = {},
                const RunContext& context = {});

}  // namespace nsprc
