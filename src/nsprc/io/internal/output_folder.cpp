#include "nsprc/io/internal/output_folder.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "nsprc/io/internal/json_text.h"
#include <utility>

#include "nsprc/io/atomic_file.h"

namespace nsprc {

OutputFolder::OutputFolder(std::filesystem::path dir) : dir_(std::move(dir)) {
  EnsureDirectory(dir_);
}

void OutputFolder::Write(const std::string& name, const std::string& text) {
  WriteFileAtomically(dir_ / name, text);
  files_.push_back(dir_ / name);
}

void OutputFolder::WriteSummary(nlohmann::ordered_json& summary) {
  std::vector<std::string> names{"summary.json"};
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir_, ec)) {
    const std::string name = entry.path().filename().string();
    if (!name.starts_with(".") && name != "summary.json") names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  summary["written"] = names;
  Write("summary.json", JsonFileText(summary) + "\n");
}

PlotResult OutputFolder::Plot(PlotSpec spec, const std::string& name) {
  spec.script = dir_ / (name + ".gp");
  spec.image = dir_ / (name + ".png");
  const PlotResult result = RenderPlot(spec);
  files_.push_back(spec.script);
  if (result.rendered) files_.push_back(spec.image);
  return result;
}

void OutputFolder::RemoveStale(const std::vector<std::string>& names) {
  for (const auto& name : names) {
    std::error_code ignored;  // absent is fine
    std::filesystem::remove(dir_ / name, ignored);
  }
}

}  // namespace nsprc
