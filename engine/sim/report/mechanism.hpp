#pragma once
// The mechanism's rows (cdp/study/mechanism.hpp) as mechanism.md and mechanism.json.

#include <string>
#include <vector>

#include "cdp/study/mechanism.hpp"

namespace cdp::report {

// mechanism.md: a title, a paragraph saying what each column measures, and the table.
std::string mechanism_markdown(const std::vector<MechanismRow>& rows);

// mechanism.json: an array of one object per row, fields named as in MechanismRow, null for
// what is not set.
std::string mechanism_json(const std::vector<MechanismRow>& rows);

}  // namespace cdp::report
