#include "nsprc/io/sweep_output.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <system_error>
#include <utility>

#include "nsprc/io/atomic_file.h"
#include "nsprc/io/csv.h"
#include "nsprc/io/iprc_output.h"
#include "nsprc/io/internal/json_text.h"
#include "nsprc/io/internal/output_folder.h"
#include "nsprc/io/internal/result_json.h"
#include "nsprc/io/internal/summary_json.h"
#include "nsprc/io/sweep_table.h"
#include "nsprc/model/format.h"

namespace nsprc {
namespace {

using Json = nlohmann::ordered_json;

// Often enough that a stopped sweep loses little; rare enough that rewriting a large table costs
// nothing next to the points themselves.
constexpr std::chrono::seconds kTableInterval{2};

// 1-based columns of sweep.csv, for the plot.
struct Columns {
  explicit Columns(int axes)
      : status(Find("status", axes)),
        multiplier(Find("max_nontrivial_multiplier", axes)),
        period(Find("period", axes)),
        same_rhythm(Find("same_rhythm", axes)),
        rhythm_period(Find("rhythm_period", axes)) {}
  static int Find(const std::string& name, int axes) {
    const auto& names = SweepResultColumns();
    return 2 + axes + static_cast<int>(std::find(names.begin(), names.end(), name) - names.begin());
  }
  int status, multiplier, period, same_rhythm, rhythm_period;
};

std::string Column(int k) { return "$" + std::to_string(k); }
std::string StatusIs(const Columns& c, const std::string& status) {
  return "strcol(" + std::to_string(c.status) + ") eq \"" + status + "\"";
}
std::string Filter(const std::string& condition, const std::string& value) {
  return condition + " ? " + value + " : NaN";
}

PlotSeries Points(const std::string& title, const std::string& expression, int point_type,
                  int line_type) {
  PlotSeries s;
  s.file = "sweep.csv";
  s.x_column = 2;  // the first swept parameter
  s.title = title;
  s.points = true;
  s.point_type = point_type;
  s.point_size = 1.3;
  s.line_type = line_type;
  s.y_expression = expression;
  return s;
}

// Period (top) and largest non-trivial |mu| (bottom) against the first swept parameter: stable
// cycles of the reference's rhythm as filled circles, of another rhythm as filled squares,
// unstable cycles as open circles, rhythms seen without the phase reference as open triangles at
// their repeat time, points with neither as crosses below the lowest period.
PlotSpec SweepPlot(const ModelSpec& spec, const ParameterSweep& sweep) {
  const Columns c(static_cast<int>(sweep.axes.size()));
  const std::string ok = StatusIs(c, "ok");
  const std::string same = "strcol(" + std::to_string(c.same_rhythm) + ") eq \"yes\"";
  const std::string unstable = StatusIs(c, "unstable");
  bool any_same = false, any_different = false, any_unstable = false, any_observed = false,
       any_none = false, any_multiplier = false;
  double low = INFINITY, high = -INFINITY;
  for (const SweepPoint& p : sweep.points) {
    any_same |= p.ok() && p.same_rhythm == RhythmMatch::kSame;
    any_different |= p.ok() && p.same_rhythm != RhythmMatch::kSame;
    any_unstable |= p.status == SweepStatus::kUnstable;
    any_observed |= p.observed;
    any_none |= std::isnan(p.rhythm_period);
    // A one-state model has no non-trivial multiplier: no panel for it.
    any_multiplier |= std::isfinite(p.max_multiplier);
    if (!std::isnan(p.rhythm_period)) {
      low = std::min(low, p.rhythm_period);
      high = std::max(high, p.rhythm_period);
    }
  }
  // Crosses for the points without a period sit just below the lowest one.
  const double floor = std::isfinite(low) ? low - 0.05 * std::max(high - low, 0.1 * low) : 0.0;

  const SweepAxis& x = sweep.axes.front();
  const int index = spec.ParameterIndex(x.name);
  const std::string unit = spec.parameters[index].unit;
  PlotSpec plot;
  plot.pad = true;
  plot.title = spec.title + ": sweep of " + EnhancedTextLiteral(x.name);
  if (any_observed) plot.title += " (simulated: a rhythm that misses the phase reference)";
  plot.x_label = AxisLabel(EnhancedTextLiteral(x.name), unit);
  PlotPanel period{AxisLabel("period", spec.time_unit), {}};
  // Multipliers span decades: log10, with an exact zero (a landing) drawn at -16.
  PlotPanel multiplier{"log_{10} of the largest non-trivial |{/Symbol m}|", {}};
  const std::string log_multiplier =
      "(" + Column(c.multiplier) + " > 1e-16 ? log10(" + Column(c.multiplier) + ") : -16)";
  if (sweep.axes.size() == 1) {
    // A line through the stable cycles, in grid order, broken where there is none.
    PlotSeries line = Points("", Filter(ok, Column(c.period)), 0, 1);
    line.points = false;
    period.series.push_back(line);
  }
  auto both = [&](const std::string& title, const std::string& condition, int pt, int lt) {
    period.series.push_back(Points(title, Filter(condition, Column(c.rhythm_period)), pt, lt));
    if (any_multiplier) {
      multiplier.series.push_back(Points(title, Filter(condition, log_multiplier), pt, lt));
    }
  };
  if (any_same) both("same rhythm", ok + " && " + same, 7, 1);
  if (any_different) both("other rhythm", ok + " && !(" + same + ")", 5, 7);
  if (any_unstable) both("unstable", unstable, 6, 4);
  if (any_observed) {
    period.series.push_back(Points("simulated",
                                   Filter("!(" + ok + ") && !(" + unstable + ") && " + "strcol(" +
                                              std::to_string(c.rhythm_period) + ") ne \"nan\"",
                                          Column(c.rhythm_period)),
                                   8, 3));
  }
  if (any_none) {
    period.series.push_back(Points(
        "no cycle",
        Filter("strcol(" + std::to_string(c.rhythm_period) + ") eq \"nan\"", FormatNumber(floor)),
        2, -1));
  }
  // Room for the key: the longest title and its sample.
  for (const PlotSeries& series : period.series) {
    plot.right_margin = std::max(plot.right_margin, static_cast<int>(series.title.size()) + 10);
  }
  plot.panels.push_back(std::move(period));
  if (!multiplier.series.empty()) plot.panels.push_back(std::move(multiplier));
  return plot;
}

Json GridJson(const ModelSpec& spec, const std::vector<SweepAxis>& axes) {
  Json grid = Json::array();
  for (const SweepAxis& axis : axes) {
    grid.push_back({{"name", axis.name},
                    {"unit", spec.parameters[spec.ParameterIndex(axis.name)].unit},
                    {"start", axis.start},
                    {"stop", axis.stop},
                    {"count", axis.count},
                    {"values", axis.Values()}});
  }
  return grid;
}

// The part of the summary known before any point is computed.
Json SweepSummary(const HybridModel& model, const SweepOptions& options,
                  const Provenance& provenance) {
  Json summary = SummaryHeader(model, provenance, "sweep");
  summary["accuracy"] = {{"cycle", AccuracyJson(options.cycle.simulation.accuracy)},
                         {"adjoint", AccuracyJson(options.iprc.accuracy)}};
  summary["status"] = "running";
  summary["grid"] = GridJson(model.spec(), options.axes);
  summary["points"] = options.NumPoints();
  summary["order"] = "grid order: the last swept parameter varies fastest";
  if (options.shard) {
    summary["shard"] = {{"index", options.shard->index},
                        {"count", options.shard->count},
                        {"points", options.PointIndices().size()},
                        {"assignment", kSweepShardAssignment},
                        {"details", "shard.csv"}};
  }
  summary["phases"] = options.iprc.phases;
  return summary;
}

Json ReferenceJson(const ParameterSweep& sweep) {
  const SweepReference& r = sweep.reference;
  Json out;
  out["source"] = r.status == CycleStatus::kOk ? "the model's values without the sweep"
                  : r.point >= 0               ? "the first ok point"
                                               : "none";
  out["status"] = ToString(r.status);  // of the cycle at the model's own values
  if (!r.message.empty()) out["message"] = r.message;
  if (r.status == CycleStatus::kOk) out["period"] = r.period;
  if (r.point >= 0) out["point"] = r.point;
  out["rhythm"] = r.rhythm;
  out["events"] = r.events;
  out["seconds"] = r.seconds;
  return out;
}

Json StatusCountsJson(const ParameterSweep& sweep) {
  Json out;
  for (int s = 0; s < kNumSweepStatuses; ++s) {
    const auto status = static_cast<SweepStatus>(s);
    out[ToString(status)] = sweep.Count(status);
  }
  out["different_rhythm"] = sweep.CountDifferentRhythm();
  out["observed_rhythm"] = std::count_if(sweep.points.begin(), sweep.points.end(),
                                         [](const SweepPoint& p) { return p.observed; });
  return out;
}

// Each distinct rhythm of the stable cycles: how many points, the first, and in how many orders
// of all their events (kinks included).
Json RhythmsJson(const ParameterSweep& sweep) {
  struct Seen {
    int points = 0;
    int first = 0;
    std::set<std::string> orders;
  };
  std::map<std::string, Seen> seen;
  std::vector<std::string> order;
  for (const SweepPoint& p : sweep.points) {
    if (!p.ok()) continue;
    auto [it, inserted] = seen.try_emplace(p.rhythm);
    if (inserted) {
      order.push_back(p.rhythm);
      it->second.first = p.index;
    }
    ++it->second.points;
    it->second.orders.insert(p.events);
  }
  Json out = Json::array();
  for (const auto& rhythm : order) {
    const Seen& s = seen[rhythm];
    out.push_back({{"rhythm", rhythm},
                   {"same_as_reference", rhythm == sweep.reference.rhythm},
                   {"points", s.points},
                   {"first_point", s.first},
                   {"event_orders", s.orders.size()}});
  }
  return out;
}

Json TimingJson(const ParameterSweep& sweep) {
  double sum = 0.0, slowest = 0.0;
  for (const SweepPoint& p : sweep.points) {
    sum += p.seconds;
    slowest = std::max(slowest, p.seconds);
  }
  return {{"total_seconds", sweep.seconds},
          {"reference_seconds", sweep.reference.seconds},
          {"points_seconds", sum},
          {"slowest_point_seconds", slowest},
          {"threads", sweep.threads}};
}

void RemoveStalePointFiles(const std::filesystem::path& folder) {
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec)) return;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file(ec) && name.starts_with("point_") && name.ends_with(".csv")) {
      std::filesystem::remove(entry.path(), ec);
    }
  }
}

}  // namespace

SweepWriter::SweepWriter(std::filesystem::path dir, const HybridModel& model,
                         const SweepOptions& options, const Provenance& provenance)
    : dir_(std::move(dir)),
      model_(model),
      options_(options),
      provenance_(provenance),
      total_(options.NumPoints()),
      last_table_(std::chrono::steady_clock::now()) {
  EnsureDirectory(dir_);
  RemoveStalePointFiles(dir_ / "iprc");
  WriteFileAtomically(dir_ / "summary.json",
                      JsonFileText(SweepSummary(model_, options_, provenance_)) + "\n");
}

void SweepWriter::Add(const SweepPoint& point) {
  if (point.ok() && point.iprc) {
    const std::string name = SweepIprcFile(point.index, total_);
    WriteFileAtomically(dir_ / name, IprcCsv(model_.spec(), *point.iprc));
    files_.push_back(dir_ / name);
  }
  SweepPoint row = point;
  row.iprc.reset();  // written already; the table needs the rest
  const auto at = std::lower_bound(done_.begin(), done_.end(), row.index,
                                   [](const SweepPoint& p, int index) { return p.index < index; });
  done_.insert(at, std::move(row));
  if (std::chrono::steady_clock::now() - last_table_ >= kTableInterval) WriteTable();
}

void SweepWriter::AddIprcFile(const SweepPoint& point, const std::filesystem::path& source,
                              const std::string& where) {
  const std::filesystem::path target = dir_ / SweepIprcFile(point.index, total_);
  const std::string text = ReadInputFile(source, where);
  CheckSweepIprcFile(text, where, model_.spec(), point);
  WriteFileAtomically(target, text);
  files_.push_back(target);
}

void SweepWriter::WriteTable() {
  WriteFileAtomically(dir_ / "sweep.csv", SweepCsv(options_.axes, done_));
  last_table_ = std::chrono::steady_clock::now();
}

SweepOutput SweepWriter::Finish(const ParameterSweep& sweep) {
  OutputFolder folder(dir_);
  folder.Write("sweep.csv", SweepCsv(sweep.axes, sweep.points));
  if (options_.shard) {
    folder.Write("shard.csv", SweepDetailsCsv(sweep.points, model_.num_states()));
  }

  Json summary = SweepSummary(model_, options_, provenance_);
  summary["status"] = sweep.interrupted ? "interrupted" : "complete";
  summary["reference"] = ReferenceJson(sweep);
  summary["status_counts"] = StatusCountsJson(sweep);
  summary["rhythms"] = RhythmsJson(sweep);
  summary["counts"] = {{"points", CountsJson(sweep.counters)}};
  summary["timing"] = TimingJson(sweep);
  summary["files"] = {{"table", "sweep.csv"},
                      {"iprc_folder", "iprc"},
                      {"iprc_files", sweep.Count(SweepStatus::kOk)}};

  SweepOutput out;
  out.plot = folder.Plot(SweepPlot(model_.spec(), sweep), "sweep");
  summary["plot"] = PlotJson(out.plot, "sweep");
  folder.WriteSummary(summary);
  out.files = folder.files();
  out.files.insert(out.files.end(), files_.begin(), files_.end());
  return out;
}

}  // namespace nsprc
