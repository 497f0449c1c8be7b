#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace nsprc {

// A stacked multi-panel plot of CSV columns, rendered by gnuplot to PNG. The .gp script is kept
// beside the image and uses relative paths, so it can be edited and re-run in that folder.
struct PlotSeries {
  std::string file;         // CSV file name, relative to the plot's folder
  int x_column = 1;         // 1-based
  int y_column = 2;         // 1-based
  double scale = 1.0;       // plotted value = column * scale
  std::string title;        // empty: no entry in the key
  bool points = false;      // dots instead of lines
  int line_type = 0;        // 0: gnuplot's next colour; else this gnuplot line type (-1: black)
  int point_type = 7;       // with `points`: gnuplot's point type (7: filled circle) ...
  double point_size = 0.4;  // ... and size
  // If set, the gnuplot expression plotted instead of column * scale, e.g. a filter on another
  // column: (strcol(3) eq "ok" ? $5 : NaN).
  std::string y_expression;
};

struct PlotPanel {
  std::string y_label;
  std::vector<PlotSeries> series;
};

struct PlotSpec {
  std::string title;
  std::string x_label;
  std::vector<PlotPanel> panels;
  int right_margin = 14;         // characters, where the key goes
  bool pad = false;              // room around the data, so that points at the ends show whole
  std::filesystem::path script;  // e.g. DIR/trajectory.gp
  std::filesystem::path image;   // e.g. DIR/trajectory.png (same folder as the script)
};

struct PlotResult {
  bool rendered = false;
  std::string message;  // why not, when not rendered
};

// Text shown literally in gnuplot's enhanced mode, which titles and labels use (so that "z_{x}"
// draws a subscript): a model's own names, such as "theta_flx", go through this.
std::string EnhancedTextLiteral(const std::string& text);

// Writes the script (always) and runs gnuplot on it (if installed). Never throws for a missing or
// failing gnuplot: the data files stay valid and the message says what happened. A panel's lines
// from a long CSV are drawn from a data block in the script: the rows and columns of the file
// that panel needs (PlotRows), so the image is the same and gnuplot reads a fraction.
PlotResult RenderPlot(const PlotSpec& spec);
// A data block standing for some of a file's columns: CSV text with x first, then `y_columns`.
struct PlotBlock {
  std::string rows;
  std::vector<int> y_columns;  // the file's, 1-based, in the block's order
};
using PlotData = std::map<std::pair<size_t, std::string>, PlotBlock>;  // by (panel, file)
std::string GnuplotScript(const PlotSpec& spec, const PlotData& blocks = {});

}  // namespace nsprc
