#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "bruteforce_arguments.h"  // SecondsText
#include "command.h"
#include "cycle_arguments.h"
#include "nsprc/io/sweep_output.h"
#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"
#include "progress_bar.h"

namespace nsprc::cli {
namespace {

// At most this many points are named in the printed summary; sweep.csv has them all.
constexpr int kNamedPoints = 6;

struct SweepArguments {
  CycleArguments cycle;
  std::vector<std::string> ranges;
  int phases = IprcOptions{}.phases;
  int threads = SweepOptions{}.threads;
};

// Validated against the model: throws InputError naming the option as typed.
SweepOptions MakeSweepOptions(const SweepArguments& args, const HybridModel& model) {
  if (args.phases < 1) {
    throw InputError("--phases must be at least 1, got " + std::to_string(args.phases));
  }
  if (args.threads < 0) {
    throw InputError("--threads must be 0 (every hardware thread) or positive, got " +
                     std::to_string(args.threads));
  }
  SweepOptions options;
  for (const auto& text : args.ranges) options.axes.push_back(ParseSweepAxis(text));
  options.cycle = args.cycle.Options();
  options.iprc.phases = args.phases;
  options.iprc.accuracy = args.cycle.accuracy.accuracy;
  options.threads = args.threads;
  options.Validate(model);
  return options;
}

std::string Values(const SweepPoint& point) {
  std::string out;
  for (size_t a = 0; a < point.values.size(); ++a) {
    out += (a ? ", " : "") + FormatNumber(point.values[a]);
  }
  return point.values.size() == 1 ? out : "(" + out + ")";
}

std::string Names(const ParameterSweep& sweep) {
  std::string out;
  for (size_t a = 0; a < sweep.axes.size(); ++a) out += (a ? ", " : "") + sweep.axes[a].name;
  return sweep.axes.size() == 1 ? out : "(" + out + ")";
}

// "gfb = 0.26" or "(gfb, dEfb) = (0.1, -80)".
std::string PointLabel(const ParameterSweep& sweep, const SweepPoint& point) {
  return Names(sweep) + " = " + Values(point);
}

// "at gfb = 0.28, 0.3, 0.32": the first few points for which `pick` holds.
template <class Pick>
std::string PointList(const ParameterSweep& sweep, Pick pick) {
  std::string out;
  int named = 0;
  for (const SweepPoint& p : sweep.points) {
    if (!pick(p)) continue;
    if (named++ == kNamedPoints) return out + ", ...";
    out += (out.empty() ? "at " + Names(sweep) + " = " : ", ") + Values(p);
  }
  return out;
}

void PrintSweep(const HybridModel& model, const ParameterSweep& sweep) {
  const std::string& unit = model.spec().time_unit;
  std::string axes;
  for (const SweepAxis& a : sweep.axes) {
    axes += (axes.empty() ? "" : " x ") + a.name + " from " + FormatNumber(a.start) + " to " +
            FormatNumber(a.stop);
  }
  const int total = static_cast<int>(sweep.points.size());
  std::cout << model.name() << ": sweep of " << axes << " (" << total
            << (total == 1 ? " point" : " points") << ") in " << SecondsText(sweep.seconds)
            << " on " << sweep.threads << (sweep.threads == 1 ? " thread" : " threads") << "\n";

  const SweepReference& ref = sweep.reference;
  if (ref.status == CycleStatus::kOk) {
    std::cout << "  reference, the model's values without the sweep: period "
              << WithUnit(Significant(ref.period, 9, true), unit) << "\n";
  } else {
    std::cout << "  reference: no usable cycle at the model's values without the sweep ("
              << ToString(ref.status) << "); rhythms are compared with "
              << (ref.point >= 0
                      ? "the first ok point, " + PointLabel(sweep, sweep.points[ref.point])
                      : std::string("nothing (no point is ok)"))
              << "\n";
  }

  const int ok = sweep.Count(SweepStatus::kOk);
  const int different = sweep.CountDifferentRhythm();
  std::cout << "  " << ok << " ok: " << ok - different << " of the reference's rhythm";
  if (different > 0) {
    std::cout << ", " << different << " of another (" << PointList(sweep, [](const SweepPoint& p) {
      return p.ok() && p.same_rhythm != RhythmMatch::kSame;
    }) << ")";
  }
  std::cout << "\n";
  for (int s = 0; s < kNumSweepStatuses; ++s) {
    const auto status = static_cast<SweepStatus>(s);
    const int count = sweep.Count(status);
    if (status == SweepStatus::kOk || count == 0) continue;
    std::cout << "  " << count << " " << ToString(status) << " ("
              << PointList(sweep, [&](const SweepPoint& p) { return p.status == status; }) << ")";
    const int observed =
        std::count_if(sweep.points.begin(), sweep.points.end(),
                      [&](const SweepPoint& p) { return p.status == status && p.observed; });
    if (observed > 0) {
      std::cout << "; " << observed << " of them oscillate without the phase reference";
    }
    std::cout << "\n";
  }
}

void PrintSweepOutput(const std::string& dir, const SweepOutput& output, int iprc_files) {
  if (!output.plot.rendered && !output.plot.message.empty()) {
    std::cout << "  plot: " << output.plot.message << "\n";
  }
  std::string names;
  for (const auto& file : output.files) {
    if (file.extension() == ".gp" || file.parent_path().filename() == "iprc") continue;
    names += (names.empty() ? "" : ", ") + file.filename().string();
  }
  if (iprc_files > 0) {
    names +=
        ", " + std::to_string(iprc_files) + (iprc_files == 1 ? " iPRC" : " iPRCs") + " in iprc/";
  }
  std::cout << "  output: " << dir << "/ (" << names << ")\n";
}

int RunSweep(const SweepArguments& args, const Provenance& provenance) {
  const auto model = args.cycle.model.Build();
  const SweepOptions options = MakeSweepOptions(args, *model);
  const std::string dir = args.cycle.OutputDir(*model);
  SweepWriter writer(dir, *model, options, provenance);
  ProgressBar bar("sweep", "points");
  bar.Update(0, options.NumPoints());  // at once: the reference cycle comes first
  const ParameterSweep sweep =
      RunParameterSweep(*model, options, [&](const SweepPoint& point, int done, int total) {
        writer.Add(point);
        bar.Update(done, total);
      });
  bar.Clear();
  const SweepOutput output = writer.Finish(sweep);
  PrintSweep(*model, sweep);
  PrintSweepOutput(dir, output, sweep.Count(SweepStatus::kOk));
  return kExitOk;  // points without a cycle are results of the sweep, not its failure
}

}  // namespace

Command AddSweepCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "sweep",
      "Period, Floquet multipliers and adjoint iPRC over a grid of parameter values, in parallel; "
      "points without a stable cycle are recorded with their status; writes sweep.csv, one iPRC "
      "per point and a plot of the period against the parameter");
  auto args = std::make_shared<SweepArguments>();
  args->cycle.AddTo(*command);
  command
      ->add_option("--param", args->ranges,
                   "A swept parameter: COUNT equally spaced values from START to STOP inclusive "
                   "(repeatable: the grid is the product, the last varying fastest)")
      ->type_name("NAME=START:STOP:COUNT")
      ->required();
  command->add_option("--phases", args->phases, "Equally spaced iPRC phases (plus event sides)")
      ->capture_default_str();
  command->add_option("--threads", args->threads, "Worker threads (0: every hardware thread)")
      ->capture_default_str();
  return {command, [args](const Provenance& p) { return RunSweep(*args, p); }};
}

}  // namespace nsprc::cli
