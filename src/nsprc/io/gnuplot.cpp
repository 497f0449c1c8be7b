#include "nsprc/io/gnuplot.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "nsprc/io/atomic_file.h"
#include "nsprc/io/internal/plot_rows.h"
#include "nsprc/model/format.h"

namespace nsprc {
namespace {

// A gnuplot string literal in single quotes: gnuplot expands `command` inside double quotes, even
// with the quotes escaped, and a model's title or unit must never run anything. A line break
// would end the command: it becomes a space.
std::string Quote(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'') {
      out += "''";
    } else {
      out += c == '\n' || c == '\r' ? ' ' : c;
    }
  }
  return out + "'";
}

// gnuplot's name for the block of `file` in panel `panel`: "$p2_trajectory_csv".
std::string BlockName(size_t panel, const std::string& file) {
  std::string name = "$p" + std::to_string(panel) + "_";
  for (char c : file) name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return name;
}

// The image is 1000 pixels wide: two buckets per pixel.
constexpr int kPlotBuckets = 2000;

// A block for each panel's long files that it only draws lines of plain columns from.
PlotData LongFiles(const PlotSpec& spec) {
  struct Use {
    int x_column = 0;
    std::vector<int> y_columns;
    bool plain = true;  // lines of plain columns, all against one x
  };
  std::map<std::string, std::string> texts;  // each file read once
  PlotData blocks;
  for (size_t p = 0; p < spec.panels.size(); ++p) {
    std::map<std::string, Use> uses;
    for (const PlotSeries& line : spec.panels[p].series) {
      Use& use = uses[line.file];
      if (use.x_column == 0) use.x_column = line.x_column;
      use.plain &= !line.points && line.y_expression.empty() && line.x_column == use.x_column;
      if (std::find(use.y_columns.begin(), use.y_columns.end(), line.y_column) ==
          use.y_columns.end()) {
        use.y_columns.push_back(line.y_column);
      }
    }
    for (const auto& [file, use] : uses) {
      if (!use.plain) continue;
      if (!texts.count(file)) {
        std::ifstream in(spec.script.parent_path() / file, std::ios::binary);
        std::ostringstream text;
        if (in) text << in.rdbuf();
        texts[file] = text.str();
      }
      auto rows = PlotRows(texts[file], use.x_column, use.y_columns, kPlotBuckets);
      if (rows) blocks[{p, file}] = {std::move(*rows), use.y_columns};
    }
  }
  return blocks;
}

}  // namespace

std::string EnhancedTextLiteral(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '_' || c == '^' || c == '{' || c == '}' || c == '@' || c == '&' || c == '~') {
      out += '\\';
    }
    out += c;
  }
  return out;
}

std::string GnuplotScript(const PlotSpec& spec, const PlotData& blocks) {
  const int panels = static_cast<int>(spec.panels.size());
  const std::string image = spec.image.filename().string();
  std::ostringstream s;
  s << "# Rendered by nsprc; re-run with: gnuplot " << spec.script.filename().string() << "\n";
  // Panels of equal height, each tall enough for its key (a line of the key is about 14 pixels).
  size_t most_series = 0;
  for (const PlotPanel& panel : spec.panels) most_series = std::max(most_series, panel.series.size());
  const int panel_height = std::max<int>(220, 14 * static_cast<int>(most_series) + 40);
  s << "set terminal pngcairo size 1000," << panel_height * panels + 80 << " font 'Sans,10'\n";
  s << "set output " << Quote(image + ".partial") << "\n";
  s << "set datafile separator ','\n";
  s << "set datafile columnheaders\n";
  for (const auto& [at, block] : blocks) {
    s << "# The rows and columns of " << at.second << " panel " << at.first + 1
      << " needs (the same lines as through all of them)\n";
    s << BlockName(at.first, at.second) << " << EOD\n" << block.rows << "EOD\n";
  }
  s << "set multiplot layout " << panels << ",1 title " << Quote(spec.title) << "\n";
  s << "set grid\nset key outside right top\nset lmargin 10\nset rmargin " << spec.right_margin
    << "\n";
  if (spec.pad) s << "set offsets graph 0.03, graph 0.03, graph 0.05, graph 0.05\n";
  for (int p = 0; p < panels; ++p) {
    const PlotPanel& panel = spec.panels[p];
    s << "set ylabel " << Quote(panel.y_label) << "\n";
    s << (p + 1 == panels ? "set xlabel " + Quote(spec.x_label) : std::string("unset xlabel"))
      << "\n";
    s << "plot ";
    for (size_t i = 0; i < panel.series.size(); ++i) {
      const PlotSeries& line = panel.series[i];
      if (i) s << ", \\\n     ";
      const auto block = blocks.find({static_cast<size_t>(p), line.file});
      int x_column = line.x_column, y_column = line.y_column;
      if (block == blocks.end()) {
        s << Quote(line.file);
      } else {
        const std::vector<int>& columns = block->second.y_columns;
        s << BlockName(static_cast<size_t>(p), line.file);
        x_column = 1;
        y_column = 2 + static_cast<int>(std::find(columns.begin(), columns.end(), line.y_column) -
                                         columns.begin());
      }
      s << " using " << x_column << ":";
      if (line.y_expression.empty()) {
        s << "($" << y_column << "*" << line.scale << ")";
      } else {
        s << "(" << line.y_expression << ")";
      }
      if (line.points) {
        s << " with points pt " << line.point_type << " ps " << line.point_size;
      } else {
        s << " with lines lw 1.5";
      }
      if (line.line_type != 0) s << " lt " << line.line_type;
      s << " title " << Quote(line.title);
    }
    s << "\n";
  }
  s << "unset multiplot\nset output\n";
  s << "system " << Quote("mv -f " + ShellQuote(image + ".partial") + " " + ShellQuote(image))
    << "\n";
  return s.str();
}

PlotResult RenderPlot(const PlotSpec& spec) {
  WriteFileAtomically(spec.script, GnuplotScript(spec, LongFiles(spec)));
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
    return {false, "gnuplot is not installed; the script " + spec.script.filename().string() +
                       " is ready to render"};
  }
  const std::string folder =
      spec.script.parent_path().empty() ? "." : spec.script.parent_path().string();
  const std::string command = "cd " + ShellQuote(folder) + " && gnuplot " +
                              ShellQuote(spec.script.filename().string()) + " 2>gnuplot.log";
  if (std::system(command.c_str()) != 0) {
    return {false, "gnuplot failed; see gnuplot.log beside " + spec.script.filename().string()};
  }
  std::filesystem::remove(spec.script.parent_path() / "gnuplot.log");
  return {true, ""};
}

}  // namespace nsprc
