#include "nsprc/io/sweep_shard_folder.h"

#include <nlohmann/json.hpp>

#include "nsprc/io/internal/json_text.h"
#include "nsprc/io/sweep_table.h"
#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"

namespace nsprc {
namespace {

using Json = nlohmann::json;

// summary.json's entries, each checked for its type; InputError names the folder and the key.
class SummaryReader {
 public:
  SummaryReader(const Json& document, std::string where)
      : document_(document), where_(std::move(where)) {}

  const Json& Get(const Json& object, const char* key, bool (Json::*is)() const,
                  const char* what) const {
    if (!object.is_object() || !object.contains(key) || !(object.at(key).*is)()) {
      throw InputError(where_ + ": its summary.json has no \"" + key + "\" (" + what + ")");
    }
    return object.at(key);
  }
  const Json& Get(const char* key, bool (Json::*is)() const, const char* what) const {
    return Get(document_, key, is, what);
  }
  std::string Text(const Json& object, const char* key) const {
    return Get(object, key, &Json::is_string, "a text").get<std::string>();
  }
  double Number(const Json& object, const char* key) const {
    return Get(object, key, &Json::is_number, "a number").get<double>();
  }
  int Whole(const Json& object, const char* key) const {
    const Json& value = Get(object, key, &Json::is_number_integer, "a whole number");
    const long number = value.get<long>();
    if (number < 0 || number > 1'000'000'000) {
      throw InputError(where_ + ": its summary.json's \"" + key + "\" is out of range");
    }
    return static_cast<int>(number);
  }
  const std::string& where() const { return where_; }

 private:
  const Json& document_;
  std::string where_;
};

CycleStatus ReadCycleStatus(const SummaryReader& read, const Json& reference) {
  const std::string code = read.Text(reference, "status");
  for (int s = 0; s <= static_cast<int>(CycleStatus::kLinearFlowFailed); ++s) {
    if (code == ToString(static_cast<CycleStatus>(s))) return static_cast<CycleStatus>(s);
  }
  throw InputError(read.where() + ": its summary.json's reference has an unknown status " +
                   QuoteInput(code));
}

SweepReference ReadReference(const SummaryReader& read, const Json& json) {
  SweepReference reference;
  reference.status = ReadCycleStatus(read, json);
  if (json.contains("message")) reference.message = read.Text(json, "message");
  if (reference.status == CycleStatus::kOk) reference.period = read.Number(json, "period");
  if (json.contains("point")) reference.point = read.Whole(json, "point");
  reference.rhythm = read.Text(json, "rhythm");
  reference.events = read.Text(json, "events");
  reference.seconds = read.Number(json, "seconds");
  return reference;
}

}  // namespace

SweepShardSummary ReadSweepShardSummary(const std::filesystem::path& dir) {
  SweepShardSummary out;
  out.dir = dir;
  out.where = QuoteInput(dir.string());
  const std::filesystem::path file = dir / "summary.json";
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw InputError(out.where + " is not a folder (give the folder of each shard)");
  }
  if (!std::filesystem::exists(file, ec)) {
    throw InputError(out.where + " has no summary.json: not the folder of a sweep's shard");
  }
  const std::string text = ReadInputFile(file, out.where + ": its summary.json");
  const Json document = ParseJsonText(text, out.where + ": its summary.json");
  out.inputs = RunInputsFromText(text, out.where + ": its summary.json");
  const SummaryReader read(document, out.where);
  if (out.inputs.result != "sweep") {
    throw InputError(out.where + " holds a " + QuoteInput(out.inputs.result) +
                     " result, not a sweep's shard");
  }
  if (!document.contains("shard")) {
    throw InputError(out.where + " holds a sweep run whole, not a shard (nsprc sweep --shard K/N)");
  }
  const Json& shard = read.Get("shard", &Json::is_object, "the shard");
  out.shard.count = read.Whole(shard, "count");
  out.shard.index = read.Whole(shard, "index");
  if (out.shard.count < 1 || out.shard.index < 1 || out.shard.index > out.shard.count) {
    throw InputError(out.where + ": its summary.json's shard " + QuoteInput(out.shard.Text()) +
                     " is not K/N with 1 <= K <= N");
  }
  out.version = read.Text(read.Get("provenance", &Json::is_object, "where it came from"), "version");
  out.status = read.Text(document, "status");
  if (out.status != "complete") return out;  // the merge refuses it, saying why
  out.reference = ReadReference(read, read.Get("reference", &Json::is_object, "the reference"));
  const Json& timing = read.Get("timing", &Json::is_object, "the timings");
  out.seconds = read.Number(timing, "total_seconds");
  out.threads = read.Whole(timing, "threads");
  return out;
}

std::vector<SweepPoint> ReadSweepShardPoints(const SweepShardSummary& summary,
                                             const std::vector<SweepAxis>& axes, int num_states) {
  const auto read = [&](const char* name) {
    std::string where = summary.where;
    where += ": its ";
    where += name;
    return ReadInputFile(summary.dir / name, where);
  };
  return ReadSweepTables(read("sweep.csv"), read("shard.csv"), axes, num_states, summary.where);
}

}  // namespace nsprc
