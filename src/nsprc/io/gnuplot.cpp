#include "nsprc/io/gnuplot.h"

#include <cstdlib>
#include <sstream>

#include "nsprc/io/atomic_file.h"

namespace nsprc {
namespace {

std::string Quote(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string ShellQuote(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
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

std::string GnuplotScript(const PlotSpec& spec) {
  const int panels = static_cast<int>(spec.panels.size());
  const std::string image = spec.image.filename().string();
  std::ostringstream s;
  s << "# Rendered by nsprc; re-run with: gnuplot " << spec.script.filename().string() << "\n";
  s << "set terminal pngcairo size 1000," << 220 * panels + 80 << " font 'Sans,10'\n";
  s << "set output " << Quote(image + ".partial") << "\n";
  s << "set datafile separator ','\n";
  s << "set datafile columnheaders\n";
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
      s << Quote(line.file) << " using " << line.x_column << ":";
      if (line.y_expression.empty()) {
        s << "($" << line.y_column << "*" << line.scale << ")";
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
  s << "system " << Quote("mv -f " + image + ".partial " + image) << "\n";
  return s.str();
}

PlotResult RenderPlot(const PlotSpec& spec) {
  WriteFileAtomically(spec.script, GnuplotScript(spec));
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
