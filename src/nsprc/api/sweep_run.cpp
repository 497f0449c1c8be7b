#include "nsprc/api/sweep_run.h"

#include <algorithm>
#include <optional>
#include <sstream>

#include "nsprc/api/cycle_run.h"
#include "nsprc/api/report_text.h"
#include "nsprc/api/internal/run_steps.h"
#include "nsprc/io/sweep_output.h"
#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"

namespace nsprc {
namespace {

// At most this many points are named in the report; sweep.csv has them all.
constexpr int kNamedPoints = 6;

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

std::string PointCount(int points) {
  return std::to_string(points) + (points == 1 ? " point" : " points");
}

// " in 12.1 s on 2 threads", with the part of the grid computed, or where it came from.
std::string WorkText(const ParameterSweep& sweep, int merged_shards) {
  const std::string threads =
      std::to_string(sweep.threads) + (sweep.threads == 1 ? " thread" : " threads");
  if (merged_shards > 0) {
    return ", merged from " + std::to_string(merged_shards) + " shards (" +
           SecondsText(sweep.seconds) + " of their runs, on up to " + threads + " each)";
  }
  const std::string time = " in " + SecondsText(sweep.seconds) + " on " + threads;
  if (!sweep.shard) return time;
  return ", shard " + sweep.shard->Text() + ": its " +
         PointCount(static_cast<int>(sweep.points.size())) + time;
}

const SweepPoint& PointAt(const ParameterSweep& sweep, int index) {
  return *std::find_if(sweep.points.begin(), sweep.points.end(),
                       [&](const SweepPoint& p) { return p.index == index; });
}

std::string SweepReport(const HybridModel& model, const ParameterSweep& sweep,
                        int merged_shards) {
  std::ostringstream out;
  const std::string& unit = model.spec().time_unit;
  std::string axes;
  for (const SweepAxis& a : sweep.axes) {
    axes += (axes.empty() ? "" : " x ") + a.name + " from " + FormatNumber(a.start) + " to " +
            FormatNumber(a.stop);
  }
  out << model.name() << ": sweep of " << axes << " (" << PointCount(sweep.grid_points) << ")"
      << WorkText(sweep, merged_shards) << "\n";

  const SweepReference& ref = sweep.reference;
  if (ref.status == CycleStatus::kOk) {
    out << "  reference, the model's values without the sweep: period "
        << WithUnit(Significant(ref.period, 9, true), unit) << "\n";
  } else {
    out << "  reference: no usable cycle at the model's values without the sweep ("
        << ToString(ref.status) << "); rhythms are compared with "
        << (ref.point >= 0 ? "the first ok point, " + PointLabel(sweep, PointAt(sweep, ref.point))
                           : std::string("nothing (no point is ok)"))
        << "\n";
  }

  const int ok = sweep.Count(SweepStatus::kOk);
  const int different = sweep.CountDifferentRhythm();
  out << "  " << ok << " ok: " << ok - different << " of the reference's rhythm";
  if (different > 0) {
    out << ", " << different << " of another (" << PointList(sweep, [](const SweepPoint& p) {
      return p.ok() && p.same_rhythm != RhythmMatch::kSame;
    }) << ")";
  }
  out << "\n";
  for (int s = 0; s < kNumSweepStatuses; ++s) {
    const auto status = static_cast<SweepStatus>(s);
    const int count = sweep.Count(status);
    if (status == SweepStatus::kOk || count == 0) continue;
    out << "  " << count << " " << ToString(status) << " ("
        << PointList(sweep, [&](const SweepPoint& p) { return p.status == status; }) << ")";
    const auto observed =
        std::count_if(sweep.points.begin(), sweep.points.end(),
                      [&](const SweepPoint& p) { return p.status == status && p.observed; });
    if (observed > 0) out << "; " << observed << " of them oscillate without the phase reference";
    out << "\n";
  }
  return out.str();
}

}  // namespace

SweepOptions SweepRunOptions::ToSweepOptions(const HybridModel& model) const {
  ValidateFields(*this);
  SweepOptions options = sweep;
  for (const auto& text : params) options.axes.push_back(ParseSweepAxis(text));
  if (!shard.empty()) options.shard = ParseSweepShard(shard);
  options.cycle = CycleRunOptions{accuracy}.ToCycleOptions();
  options.iprc = iprc;
  options.iprc.accuracy = accuracy;
  options.Validate(model);
  return options;
}

void SweepRunOptions::CheckRequest(const ModelRequest& request) const {
  for (const std::string& text : params) {
    const std::string name = ParseSweepAxis(text).name;
    for (const auto& [set, value] : request.settings) {
      if (set != name) continue;
      throw InputError(QuoteInput(name) + " is both swept (--param " + QuoteInput(text) +
                       ") and set (--set " + QuoteInput(set + "=" + value) +
                       "): give one or the other");
    }
  }
}

std::string SweepRunOptions::FolderName(const std::string& model) const {
  if (shard.empty()) return model;
  std::string name = model + "-shard-";
  for (const char c : shard) name += c == '/' ? std::string("-of-") : std::string(1, c);
  return name;
}

SweepRun RunSweep(const HybridModel& model, const SweepRunOptions& options,
                  const RunContext& context) {
  const Stopwatch clock;
  const SweepOptions sweep_options = options.ToSweepOptions(model);
  auto run = StartRecord<SweepRun>("sweep", model, options);
  StagedOutput stage(context);
  std::optional<SweepWriter> writer;
  if (stage.active()) {
    writer.emplace(stage.dir(), model, sweep_options,
                   ProvenanceOf(*context.output, options));
  }
  if (context.progress) {  // the reference first
    context.progress(0, static_cast<int>(sweep_options.PointIndices().size()));
  }
  run.sweep = RunParameterSweep(model, sweep_options,
                                [&](const SweepPoint& point, int done, int total) {
                                  if (writer) writer->Add(point);
                                  if (context.progress) context.progress(done, total);
                                });
  if (run.sweep.interrupted) {
    run.status = {"interrupted", "interrupted after " +
                                     std::to_string(run.sweep.points.size() -
                                                    run.sweep.Count(SweepStatus::kInterrupted)) +
                                     " of " + std::to_string(run.sweep.points.size()) + " points"};
  }
  if (writer) run.output = stage.Commit(writer->Finish(run.sweep));
  run.seconds = clock.Seconds();
  return run;
}

std::string SweepRun::ResultsReport() const {
  return SweepReport(*model, sweep, merged_shards);
}

std::string SweepRun::FilesText() const {
  std::string files = FilesReport(output, "iprc");
  const int iprcs = sweep.Count(SweepStatus::kOk);
  if (iprcs > 0 && files.size() > 2) {
    // "... summary.json)" -> "... summary.json, 3 iPRCs in iprc/)"
    files.insert(files.size() - 2,
                 ", " + std::to_string(iprcs) + (iprcs == 1 ? " iPRC" : " iPRCs") + " in iprc/");
  }
  return files;
}

std::string SweepRun::BriefReport() const {
  std::string part;
  if (sweep.shard) {
    part = " (shard " + sweep.shard->Text() + ": " +
           PointCount(static_cast<int>(sweep.points.size())) + ")";
  }
  return model->name() + ": sweep of " + PointCount(sweep.grid_points) + part + ", " +
         std::to_string(sweep.Count(SweepStatus::kOk)) + " ok";
}

}  // namespace nsprc
