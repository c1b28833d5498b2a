// The number and CSV-field formatting every output file shares.
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

namespace rockdem::workbench {

// The one number formatter: a printf format (%.12g: every digit that matters), −0 written as 0.
std::string format_number(double v, const char* format = "%.12g");
// A CSV field: as it is, or quoted (quotes doubled) when it holds a comma, quote or newline.
std::string csv_field(const std::string& text);
nlohmann::json optional_number(const std::optional<double>& v);

}  // namespace rockdem::workbench
