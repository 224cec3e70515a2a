// Drawing with gnuplot: its quoting, what is said when it is missing, and (when it is
// installed) a script drawn and a failing one reported.

#include "report/gnuplot.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "report/format.hpp"
#include "report_testing.hpp"

namespace cdp::report {
namespace {

using testing::TempDir;

bool has_gnuplot() { return std::system("gnuplot --version >/dev/null 2>&1") == 0; }

TEST(Gnuplot, Quote) {
  EXPECT_EQ(gp_quote("crossroad"), "\"crossroad\"");
  EXPECT_EQ(gp_quote("a \"b\" c\\d"), "\"a \\\"b\\\" c\\\\d\"");
}

TEST(Gnuplot, AMissingProgramIsSaidAndLeavesNoOldPicture) {
  const TempDir dir;
  FigureOptions o;
  o.gnuplot = "/nonexistent/gnuplot";
  const Gnuplot g = find_gnuplot(o);
  EXPECT_NE(g.status, 0);
  EXPECT_TRUE(g.terminal.empty());
  EXPECT_EQ(g.script_terminal(), "pngcairo");  // the script still names a terminal
  write_text(dir.path() / "fig.png", "a picture of an earlier run");
  const std::string why = draw_figure(dir.path(), "fig", g);
  EXPECT_NE(why.find("'/nonexistent/gnuplot') not found or not working; fig.png not drawn"),
            std::string::npos)
      << why;
  EXPECT_NE(why.find("gnuplot fig.gp"), std::string::npos) << why;  // how to draw it later
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "fig.png"));
}

TEST(Gnuplot, DrawsAScriptAndReportsAFailingOne) {
  if (!has_gnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  const TempDir dir;
  const Gnuplot g = find_gnuplot({});
  ASSERT_EQ(g.status, 0);
  ASSERT_FALSE(g.terminal.empty());
  write_text(dir.path() / "line.gp",
             "set terminal " + g.terminal + " size 200,100\nset output 'line.png'\nplot x\n");
  EXPECT_EQ(draw_figure(dir.path(), "line", g), "");
  EXPECT_GT(std::filesystem::file_size(dir.path() / "line.png"), 0u);

  write_text(dir.path() / "bad.gp", "plot 'no-such-file.dat'\n");
  const std::string why = draw_figure(dir.path(), "bad", g);
  EXPECT_EQ(why.rfind("gnuplot failed on bad.gp: ", 0), 0u) << why;
}

}  // namespace
}  // namespace cdp::report
