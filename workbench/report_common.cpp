#include "report_common.h"

#include <cstdio>

namespace rockdem::workbench {

using nlohmann::json;

std::string format_number(double v, const char* format) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, format, v + 0.0);  // + 0.0 writes −0 as 0
    return buffer;
}

json optional_number(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

}  // namespace rockdem::workbench
