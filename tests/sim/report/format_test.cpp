// The report's shared forms: numbers as the tables and the raw data write them, JSON's null, a
// file written whole, and names listed once.

#include "report/format.hpp"

#include <gtest/gtest.h>

#include <charconv>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "report_testing.hpp"

namespace cdp::report {
namespace {

using testing::read_text;
using testing::TempDir;

TEST(Format, Fixed) {
  EXPECT_EQ(fixed(2.5, 1), "2.5");
  EXPECT_EQ(fixed(1.0 / 3, 3), "0.333");
  EXPECT_EQ(fixed(7, 4), "7.0000");
  EXPECT_EQ(fixed(-0.001, 2), "-0.00");  // as printf has it; paired.cpp's steps drop the sign
  EXPECT_EQ(fixed(std::optional<double>(0.25), 2), "0.25");
  EXPECT_EQ(fixed(std::optional<double>(), 2), "-");
  EXPECT_EQ(fixed(std::optional<double>(), 2, "n/a"), "n/a");
}

TEST(Format, ExactReadsBackAsTheSameDouble) {
  EXPECT_EQ(exact(0.5), "0.5");
  EXPECT_EQ(exact(0.1 + 0.2), "0.30000000000000004");
  for (const double v : {1.0 / 3, -1.0 / 7, 1e-300, 12.345}) {
    const std::string s = exact(v);
    double back = 0;
    std::from_chars(s.data(), s.data() + s.size(), back);
    EXPECT_EQ(back, v) << s;
  }
}

TEST(Format, JsonOrNull) {
  EXPECT_EQ(json_or_null(1.5), nlohmann::json(1.5));
  EXPECT_TRUE(json_or_null(std::nullopt).is_null());
}

TEST(Format, WriteTextWritesTheBytesAndNamesTheFileItCannotWrite) {
  const TempDir dir;
  write_text(dir.path() / "a.txt", "one\r\ntwo");
  write_text(dir.path() / "b.txt", "old and long");
  write_text(dir.path() / "b.txt", "new");  // replaced, not appended to
  EXPECT_EQ(read_text(dir.path() / "a.txt"), "one\r\ntwo");
  EXPECT_EQ(read_text(dir.path() / "b.txt"), "new");
  const auto missing = dir.path() / "no-such-folder" / "c.txt";
  try {
    write_text(missing, "x");
    ADD_FAILURE() << "wrote into a missing folder";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  }
}

TEST(Format, AddOnceKeepsTheFirstOrder) {
  std::vector<std::string> names;
  for (const char* n : {"b", "a", "b", "c", "a"}) add_once(names, n);
  EXPECT_EQ(names, (std::vector<std::string>{"b", "a", "c"}));
}

}  // namespace
}  // namespace cdp::report
