#include "nsprc/api/report_text.h"

#include <cmath>
#include <sstream>

namespace nsprc {

std::string Significant(double value, int digits, bool trailing_zeros) {
  std::ostringstream text;
  text.precision(digits);
  if (trailing_zeros) text << std::showpoint;
  text << value;
  return text.str();
}

std::string SecondsText(double seconds) { return Significant(seconds, 3) + " s"; }

std::string DurationText(double seconds) {
  return seconds < 1 ? Significant(seconds * 1e3, 3) + " ms" : SecondsText(seconds);
}

std::string CycleReport(const HybridModel& model, const LimitCycle& cycle) {
  std::ostringstream out;
  const std::string& unit = model.spec().time_unit;
  out << model.name() << ": limit cycle found in " << Significant(cycle.seconds * 1e3, 3)
      << " ms (transient of " << cycle.transient_periods << " periods, "
      << cycle.newton_iterations << " Newton iterations, " << cycle.counters.steps << " steps)\n";
  if (!cycle.start.empty()) out << "  started from " << cycle.start << "\n";
  out << "  period: " << WithUnit(Significant(cycle.period, 9, true), unit) << "\n";
  out << "  Floquet multipliers |mu|:";
  for (size_t i = 0; i < cycle.multipliers.size(); ++i) {
    out << (i ? ", " : " ") << Significant(std::abs(cycle.multipliers[i]), 4);
    if (cycle.multipliers[i] == cycle.trivial_multiplier) out << " (trivial)";
  }
  out << "\n  diagnostics: trivial multiplier error "
      << Significant(cycle.trivial_multiplier_error, 2) << ", closure residual "
      << Significant(cycle.closure_residual, 2) << "\n";
  if (!std::isnan(cycle.swept_trivial_multiplier_error)) {
    out << "  note: the monodromy was integrated by CVODES: along the integrator's steps (the "
           "Magnus sweep) its trivial multiplier was off by "
        << Significant(cycle.swept_trivial_multiplier_error, 2) << "\n";
  }
  if (!cycle.coincident_events.empty()) {
    out << "  note: " << cycle.coincident_events
        << " change the flow at one instant: the return map is not differentiable there, so the "
           "multipliers are one side's and the cycle has no iPRC\n";
  }
  return out.str();
}

RunStatus CycleFailureStatus(const LimitCycle& cycle) {
  return {ToString(cycle.status),
          "no usable limit cycle (" + std::string(ToString(cycle.status)) + "): " + cycle.message};
}

RunStatus AdjointFailureStatus(const Iprc& iprc) {
  return {"adjoint_failed", "adjoint iPRC failed (" + std::string(iprc.code()) + "): " +
                                iprc.message};
}

std::string FilesReport(const WrittenFiles& output, const std::string& skip_folder) {
  if (!output.written()) return "";
  std::string text;
  if (!output.plot.rendered && !output.plot.message.empty()) {
    text += "  plot: " + output.plot.message + "\n";
  }
  std::string names;
  for (const auto& file : output.files) {
    if (file.extension() == ".gp") continue;  // the plot's script goes unmentioned
    if (!skip_folder.empty() && file.parent_path().filename() == skip_folder) continue;
    names += (names.empty() ? "" : ", ") + file.filename().string();
  }
  return text + "  output: " + output.dir.string() + "/ (" + names + ")\n";
}

std::string RunRecord::Report(const ReportParts& parts) const {
  std::string text;
  const LimitCycle* cycle = StartingCycle();
  if (parts.cycle && cycle != nullptr && cycle->ok()) text += CycleReport(*model, *cycle);
  text += ResultsReport();
  if (parts.status && !ok()) text += StatusLine(*this) + "\n";
  if (parts.files) text += FilesText();
  return text;
}

std::string RunRecord::FilesText() const { return FilesReport(output); }

std::string StatusLine(const RunRecord& run) {
  if (run.ok()) return "";
  return run.status.message.empty() ? run.status.code : run.status.message;
}

}  // namespace nsprc
