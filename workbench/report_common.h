// The number formatting every output file shares.
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

namespace rockdem::workbench {

// The one number formatter: a printf format (%.12g: every digit that matters), −0 written as 0.
std::string format_number(double v, const char* format = "%.12g");
nlohmann::json optional_number(const std::optional<double>& v);

}  // namespace rockdem::workbench
