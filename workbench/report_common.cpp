#include "report_common.h"

#include "version.h"

#include <cmath>
#include <cstdio>
#include <unistd.h>

namespace rockdem::workbench {

using nlohmann::json;

std::string format_number(double v, const char* format) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, format, v + 0.0);  // + 0.0 writes −0 as 0
    return buffer;
}

json optional_number(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

namespace {

// FNV-1a: a stable fingerprint of the preset text for the provenance record.
std::string preset_hash(const std::string& text) {
    std::uint64_t h = 1469598103934665603ull;
    for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
    char buffer[17];
    std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(h));
    return buffer;
}

}  // namespace

void add_targets_and_provenance(json& result, const Scenario& scenario, int threads) {
    json targets = json::object();
    for (const auto& [key, target] : scenario.targets) {
        const json measured = result.contains(key) ? result[key] : json(nullptr);
        json t = {{"target", target}, {"measured", measured}};
        t["error_pct"] = measured.is_number() && target != 0.0
                             ? json((measured.get<double>() - target) / std::abs(target) * 100.0) : json(nullptr);
        targets[key] = t;
    }
    result["targets"] = targets;
    result["targets_source"] = scenario.targets_source;
    char host[256] = "unknown";
    gethostname(host, sizeof host - 1);
    result["provenance"] = {
        {"rockdem_version", ROCKDEM_VERSION}, {"git_commit", ROCKDEM_GIT_COMMIT},
        {"preset_file", scenario.file},       {"preset_hash", preset_hash(scenario.document_text())},
        {"threads", threads},                 {"machine", host},
    };
    result["preset"] = scenario.document;
}

}  // namespace rockdem::workbench
