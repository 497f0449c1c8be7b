#include "cycle_arguments.h"

#include <iostream>
#include <sstream>

namespace nsprc::cli {

void CycleArguments::AddTo(CLI::App& command) {
  model.AddTo(command);
  accuracy.AddTo(command);
  command.add_option("--out", out, "Output folder (default: nsprc-out/MODEL)");
}

CycleOptions CycleArguments::Options() const {
  CycleOptions options;
  options.simulation.accuracy = accuracy.accuracy;
  options.Validate();
  return options;
}

std::string CycleArguments::OutputDir(const HybridModel& instance) const {
  return out.empty() ? DefaultOutputDir(instance.name()) : out;
}

std::string Significant(double value, int digits, bool trailing_zeros) {
  std::ostringstream text;
  text.precision(digits);
  if (trailing_zeros) text << std::showpoint;
  text << value;
  return text.str();
}

std::string WithUnit(const std::string& number, const std::string& unit) {
  return unit == "1" ? number : number + " " + unit;
}

void PrintCycle(const HybridModel& model, const LimitCycle& cycle) {
  const std::string& unit = model.spec().time_unit;
  std::cout << model.name() << ": limit cycle found in " << Significant(cycle.seconds * 1e3, 3)
            << " ms (transient of " << cycle.transient_periods << " periods, "
            << cycle.newton_iterations << " Newton iterations, " << cycle.counters.steps
            << " steps)\n";
  std::cout << "  period: " << WithUnit(Significant(cycle.period, 9, true), unit) << "\n";
  std::cout << "  Floquet multipliers |mu|:";
  for (size_t i = 0; i < cycle.multipliers.size(); ++i) {
    std::cout << (i ? ", " : " ") << Significant(std::abs(cycle.multipliers[i]), 4);
    if (cycle.multipliers[i] == cycle.trivial_multiplier) std::cout << " (trivial)";
  }
  std::cout << "\n  diagnostics: trivial multiplier error "
            << Significant(cycle.trivial_multiplier_error, 2) << ", closure residual "
            << Significant(cycle.closure_residual, 2) << "\n";
}

void PrintCycleFailure(const LimitCycle& cycle) {
  std::cerr << "nsprc: no usable limit cycle (" << ToString(cycle.status) << "): " << cycle.message
            << "\n";
}

void PrintOutput(const std::string& dir, const CycleOutput& output) {
  if (!output.plot.rendered && !output.plot.message.empty()) {
    std::cout << "  plot: " << output.plot.message << "\n";
  }
  std::string names;
  for (const auto& file : output.files) {
    if (file.extension() == ".gp") continue;  // the plot's script goes unmentioned, as for simulate
    names += (names.empty() ? "" : ", ") + file.filename().string();
  }
  std::cout << "  output: " << dir << "/ (" << names << ")\n";
}

}  // namespace nsprc::cli
