#pragma once
// What every file of the study's report writes the same way: numbers as text, a file written
// whole, and the lists of names the tables and figures run over.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace cdp::report {

// `v` with `decimals` digits after the point ("%.*f"): the tables' form.
std::string fixed(double v, int decimals);
// The same, or `none` when there is no value.
std::string fixed(const std::optional<double>& v, int decimals, const char* none = "-");

// The shortest text that reads back as the same double (std::to_chars' promise): the form of
// the raw data, which is read back (episodes.csv) or replotted.
std::string exact(double v);

// The value, or JSON's null when there is none.
nlohmann::json json_or_null(const std::optional<double>& v);

// Writes `text` to `file` as it is (binary), replacing it. Throws std::runtime_error naming the
// file when it cannot be opened or written.
void write_text(const std::filesystem::path& file, const std::string& text);

// Appends `name` unless `names` holds it already: the distinct names of a table's rows, in the
// order they first appear.
void add_once(std::vector<std::string>& names, const std::string& name);

}  // namespace cdp::report
