#pragma once

// Internal to the io layer: one command's output folder, so that every writer writes each file
// whole or not at all and reports the same list of what it wrote.

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "nsprc/io/gnuplot.h"

namespace nsprc {

class OutputFolder {
 public:
  // Creates the folder if needed; throws InputError if the path is not a folder.
  explicit OutputFolder(std::filesystem::path dir);

  // Writes DIR/name atomically.
  void Write(const std::string& name, const std::string& text);
  // Writes DIR/summary.json, last, with "written": the folder's entries, this file among them
  // (a later run into the folder refuses it if it holds others: files of the user's own).
  void WriteSummary(nlohmann::ordered_json& summary);
  // Writes DIR/name.gp and, if gnuplot runs, DIR/name.png; `spec`'s script and image are set here.
  PlotResult Plot(PlotSpec spec, const std::string& name);
  // Removes result files an earlier run left here (DIR/name for each name), so that a failed run's
  // summary.json does not sit beside results it did not produce.
  void RemoveStale(const std::vector<std::string>& names);

  const std::filesystem::path& dir() const { return dir_; }
  const std::vector<std::filesystem::path>& files() const { return files_; }

 private:
  std::filesystem::path dir_;
  std::vector<std::filesystem::path> files_;
};

}  // namespace nsprc
