#include "nsprc/api/sweep_merge.h"

#include <algorithm>
#include <map>
#include <optional>
#include <type_traits>
#include <variant>

#include "nsprc/api/internal/recorded_model.h"
#include "nsprc/api/internal/run_steps.h"
#include "nsprc/io/sweep_output.h"
#include "nsprc/io/sweep_shard_folder.h"
#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"

namespace nsprc {
namespace {

// At most this many points are named in a message.
constexpr int kNamedPoints = 6;

std::string OptionText(const OptionValue& value) {
  return std::visit(
      [](const auto& v) -> std::string {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::monostate>) {
          return "unset";
        } else if constexpr (std::is_same_v<T, bool>) {
          return v ? "true" : "false";
        } else if constexpr (std::is_same_v<T, long>) {
          return std::to_string(v);
        } else if constexpr (std::is_same_v<T, double>) {
          return FormatNumber(v);
        } else if constexpr (std::is_same_v<T, std::string>) {
          return QuoteInput(v);
        } else {  // a list: each item as an option of its own
          std::string text = "[";
          for (const auto& item : v) {
            text += (text.size() > 1 ? ", " : "") + OptionText(OptionValue(item));
          }
          return text + "]";
        }
      },
      value);
}

// Everything that makes two shards parts of one sweep, by name: what each field is, as text.
std::map<std::string, std::string> SweepIdentity(const SweepShardSummary& s) {
  std::map<std::string, std::string> fields;
  // The same definition wherever the file was: the digest, where runs record one, else the name.
  if (s.inputs.model_digest.empty()) {
    fields["the model"] = QuoteInput(s.inputs.model);
  } else {
    fields["the model's definition (digest)"] = s.inputs.model_digest;
  }
  fields["nsprc's version"] = QuoteInput(s.version);
  fields["number of shards"] = std::to_string(s.shard.count);
  for (const auto& [name, value] : s.inputs.parameters) {
    fields["parameter " + QuoteInput(name)] = FormatNumber(value);
  }
  for (const auto& [name, value] : s.inputs.choices) {
    fields["choice " + QuoteInput(name)] = QuoteInput(value);
  }
  // The points do not depend on the shard's index or its thread count.
  for (const OptionEntry& entry : s.inputs.options) {
    if (entry.name == "shard" || entry.name == "threads") continue;
    fields["option " + QuoteInput(entry.name)] = OptionText(entry.value);
  }
  return fields;
}

void CheckSameSweep(const SweepShardSummary& first, const SweepShardSummary& other) {
  const auto ours = SweepIdentity(first), theirs = SweepIdentity(other);
  std::map<std::string, std::string> all = ours;
  all.insert(theirs.begin(), theirs.end());
  for (const auto& entry : all) {
    const auto a = ours.find(entry.first), b = theirs.find(entry.first);
    const std::string in_first = a == ours.end() ? "absent" : a->second;
    const std::string in_other = b == theirs.end() ? "absent" : b->second;
    if (in_first == in_other) continue;
    throw InputError(other.where + " and " + first.where + " are shards of different sweeps: " +
                     entry.first + " is " + in_other + " in " + other.where + ", " + in_first +
                     " in " + first.where);
  }
}

void CheckComplete(const SweepShardSummary& s) {
  if (s.status == "complete") return;
  throw InputError(s.where + " (shard " + s.shard.Text() + ") did not complete: its status is " +
                   QuoteInput(s.status) + "; run it again (nsprc rerun on its summary.json) " +
                   "before merging");
}

// "shards 2/5 and 4/5 (40 of the 100 points: 1, 3, 6, 8, 11, 13, ...)".
std::string MissingShards(const std::vector<int>& missing, int count, int grid_points) {
  std::vector<int> points;
  std::string names = missing.size() == 1 ? "shard " : "shards ";
  for (size_t m = 0; m < missing.size(); ++m) {
    const SweepShard shard{missing[m], count};
    names += m == 0 ? "" : m + 1 == missing.size() ? " and " : ", ";
    names += shard.Text();
    const std::vector<int> own = shard.Points(grid_points);
    points.insert(points.end(), own.begin(), own.end());
  }
  std::sort(points.begin(), points.end());
  std::string list;
  for (int k = 0; k < static_cast<int>(points.size()); ++k) {
    if (k == kNamedPoints) {
      list += ", ...";
      break;
    }
    list += (k ? ", " : "") + std::to_string(points[k]);
  }
  return names + " (" + std::to_string(points.size()) + " of the " + std::to_string(grid_points) +
         " points: " + list + ")";
}

// The shards by their index K (1 to N): each once, none missing.
std::vector<const SweepShardSummary*> ByIndex(const std::vector<SweepShardSummary>& shards,
                                              int grid_points) {
  const int count = shards.front().shard.count;
  std::vector<const SweepShardSummary*> by_index(count + 1, nullptr);
  for (const SweepShardSummary& s : shards) {
    const SweepShardSummary*& slot = by_index[s.shard.index];
    if (slot != nullptr) {
      throw InputError("shard " + s.shard.Text() + " is given twice: " + slot->where + " and " +
                       s.where);
    }
    slot = &s;
  }
  std::vector<int> missing;
  for (int k = 1; k <= count; ++k) {
    if (by_index[k] == nullptr) missing.push_back(k);
  }
  if (!missing.empty()) {
    throw InputError("missing " + MissingShards(missing, count, grid_points) +
                     ": none of the folders given holds " + (missing.size() == 1 ? "it" : "them"));
  }
  return by_index;
}

// A shard's points must be exactly those the assignment gives it, each ok one with its iPRC file
// (whether it is whole is seen as it is copied: SweepWriter::AddIprcFile).
void CheckPoints(const SweepShardSummary& s, const std::vector<SweepPoint>& points,
                 int grid_points) {
  const std::vector<int> expected = s.shard.Points(grid_points);
  std::vector<int> found;
  for (const SweepPoint& p : points) found.push_back(p.index);
  const std::string where = s.where + " (shard " + s.shard.Text() + ")";
  for (size_t k = 0; k < std::max(found.size(), expected.size()); ++k) {
    if (k < found.size() && k < expected.size() && found[k] == expected[k]) continue;
    if (k < found.size() && !s.shard.Contains(found[k])) {
      throw InputError(where + ": its sweep.csv holds point " + std::to_string(found[k]) +
                       ", which is not the shard's");
    }
    throw InputError(where + ": its sweep.csv lacks point " + std::to_string(expected[k]) +
                     " of the shard");
  }
  for (const SweepPoint& p : points) {
    const std::string file = SweepIprcFile(p.index, grid_points);
    std::error_code ec;
    if (p.ok() && !std::filesystem::is_regular_file(s.dir / file, ec)) {
      throw InputError(where + ": point " + std::to_string(p.index) + " is ok but its " + file +
                       " is missing");
    }
  }
}

}  // namespace

SweepRun MergeSweepShards(const std::vector<std::filesystem::path>& folders,
                          const RunContext& context) {
  const Stopwatch clock;
  if (folders.empty()) {
    throw InputError("no folders given: a merge needs the folders of the sweep's shards");
  }
  // The merged sweep replaces its folder whole: into a shard's, that shard would be gone.
  if (context.output) {
    std::error_code ec;
    const auto out = std::filesystem::weakly_canonical(context.output->dir, ec);
    for (const auto& dir : folders) {
      std::error_code same_ec;
      if (!ec && std::filesystem::weakly_canonical(dir, same_ec) == out && !same_ec) {
        throw InputError("the output folder " + QuotePath(context.output->dir.string()) +
                         " is one of the shards' folders: the merged sweep would replace it; "
                         "choose another --out");
      }
    }
  }
  std::vector<SweepShardSummary> shards;
  for (const auto& dir : folders) shards.push_back(ReadSweepShardSummary(dir));
  // Shard 1 first: the merged sweep takes its thread count and reference.
  std::stable_sort(shards.begin(), shards.end(), [](const auto& a, const auto& b) {
    return a.shard.index < b.shard.index;
  });
  for (const SweepShardSummary& s : shards) CheckComplete(s);
  for (const SweepShardSummary& s : shards) CheckSameSweep(shards.front(), s);

  // The sweep as a single run would have been given it.
  const SweepShardSummary& first = shards.front();
  const std::unique_ptr<HybridModel> model = LoadRecordedModel(first.inputs, first.where);
  SweepRunOptions options;
  ApplyOptions(first.inputs.options, first.where, options);
  options.shard.clear();
  const SweepOptions sweep_options = options.ToSweepOptions(*model);
  const int grid_points = sweep_options.NumPoints();
  const std::vector<const SweepShardSummary*> by_index = ByIndex(shards, grid_points);

  ParameterSweep sweep;
  sweep.axes = sweep_options.axes;
  sweep.grid_points = grid_points;
  sweep.points.resize(grid_points);
  sweep.reference = by_index[1]->reference;
  sweep.threads = 1;
  for (const SweepShardSummary& s : shards) {
    std::vector<SweepPoint> points = ReadSweepShardPoints(s, sweep.axes, model->num_states());
    CheckPoints(s, points, grid_points);
    for (SweepPoint& p : points) sweep.points[p.index] = std::move(p);
    sweep.seconds += s.seconds;
    sweep.threads = std::max(sweep.threads, s.threads);
  }
  for (const SweepPoint& p : sweep.points) sweep.counters += p.counters;
  MatchRhythms(sweep);

  auto run = StartRecord<SweepRun>("sweep", *model, options);
  run.merged_shards = static_cast<int>(shards.size());
  StagedOutput stage(context);
  std::optional<SweepWriter> writer;
  if (stage.active()) {
    writer.emplace(stage.dir(), *model, sweep_options, ProvenanceOf(*context.output, options));
  }
  for (const SweepPoint& p : sweep.points) {
    if (writer && p.ok()) {
      const SweepShardSummary& from = *by_index[p.index % first.shard.count + 1];
      const std::string file = SweepIprcFile(p.index, grid_points);
      writer->AddIprcFile(p, from.dir / file, from.where + ": its " + file);
    }
    if (context.progress) context.progress(p.index + 1, grid_points);
  }
  run.sweep = std::move(sweep);
  if (writer) run.output = stage.Commit(writer->Finish(run.sweep));
  run.seconds = clock.Seconds();
  return run;
}

}  // namespace nsprc
