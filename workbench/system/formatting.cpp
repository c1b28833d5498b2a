#include "workbench/system/formatting.h"

#include <cstdio>

namespace rockdem::workbench {

using nlohmann::json;

std::string format_number(double v, const char* format) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, format, v + 0.0);  // + 0.0 writes −0 as 0
    return buffer;
}

json optional_number(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

std::string csv_field(const std::string& text) {
    if (text.find_first_of(",\"\n") == std::string::npos) return text;
    std::string quoted = "\"";
    for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
    return quoted + "\"";
}

}  // namespace rockdem::workbench
