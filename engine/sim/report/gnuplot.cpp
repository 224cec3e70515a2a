#include "report/gnuplot.hpp"

#include <cstdio>
#include <utility>

namespace cdp::report {

namespace {

// Quotes a string for a POSIX shell.
std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Runs a shell command and returns its status and what it printed (stdout and stderr).
std::pair<int, std::string> run_capture(const std::string& command) {
  std::string output;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return {-1, output};
  char buf[4096];
  while (const std::size_t n = std::fread(buf, 1, sizeof buf, pipe)) output.append(buf, n);
  return {::pclose(pipe), output};
}

}  // namespace

Gnuplot find_gnuplot(const FigureOptions& options) {
  Gnuplot g;
  g.program = options.gnuplot;
  // `set terminal` lists the terminals on stderr, which run_capture takes too.
  const auto [status, terminals] = run_capture(shell_quote(g.program) + " -e 'set terminal'");
  g.status = status;
  if (status == 0) {
    if (terminals.find("pngcairo") != std::string::npos) {
      g.terminal = "pngcairo";
    } else if (terminals.find(" png ") != std::string::npos) {
      g.terminal = "png";
    }
  }
  return g;
}

std::string gp_quote(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

std::string draw_figure(const std::filesystem::path& dir, const std::string& stem,
                        const Gnuplot& gnuplot) {
  const std::string script = stem + ".gp", png = stem + ".png";
  std::filesystem::remove(dir / png);  // never leave the picture of an earlier run
  if (gnuplot.status != 0) {
    return "gnuplot ('" + gnuplot.program + "') not found or not working; " + png +
           " not drawn (install gnuplot-nox, then run: cd " + dir.string() + " && gnuplot " +
           script + ")";
  }
  if (gnuplot.terminal.empty())
    return "gnuplot has neither the pngcairo nor the png terminal; " + png + " not drawn";
  const auto [status, output] = run_capture("cd " + shell_quote(dir.string()) + " && " +
                                            shell_quote(gnuplot.program) + " " + script);
  if (status != 0 || !std::filesystem::exists(dir / png))
    return "gnuplot failed on " + script + ": " + output;
  return {};
}

}  // namespace cdp::report
