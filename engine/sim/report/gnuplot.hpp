#pragma once
// The study's figures as gnuplot data and scripts, so that a researcher can restyle them, and
// their pictures, drawn by gnuplot when it is installed. A missing or failing gnuplot is not an
// error: the data and the script are written anyway, and the caller is told why there is no
// picture.

#include <filesystem>
#include <string>

namespace cdp::report {

struct FigureOptions {
  std::string gnuplot = "gnuplot";  // the program; tests name a missing one
};

// The gnuplot this machine has, asked once per figure.
struct Gnuplot {
  std::string program;
  int status = -1;       // of `gnuplot -e 'set terminal'`; 0: it runs
  std::string terminal;  // pngcairo, else png; empty when it has neither or does not run
  // The terminal a script names: the one found, else pngcairo, so that the script still draws
  // on a machine that has it.
  std::string script_terminal() const { return terminal.empty() ? "pngcairo" : terminal; }
};

// Runs `options.gnuplot -e 'set terminal'`, which lists the terminals (pngcairo draws
// anti-aliased text and bars; the libgd png terminal is the fallback some builds have instead).
Gnuplot find_gnuplot(const FigureOptions& options);

// A string quoted for gnuplot (double quotes, backslash escapes).
std::string gp_quote(const std::string& s);

// Runs STEM.gp (already written in `dir`) to draw STEM.png, after removing the picture of an
// earlier run. Returns an empty string on success, else why there is no picture.
std::string draw_figure(const std::filesystem::path& dir, const std::string& stem,
                        const Gnuplot& gnuplot);

}  // namespace cdp::report
