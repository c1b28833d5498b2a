#include "workbench/preset/curve_file.h"

#include "workbench/preset/preset_reader.h"
#include "workbench/system/formatting.h"

#include <cmath>
#include <cstdio>
#include <fstream>

namespace rockdem::workbench {

std::vector<CurvePoint> read_curve_csv(const std::string& file) {
    std::ifstream in(file);
    if (!in) throw PresetError(file, "", "cannot open the curve file");
    std::string line;
    std::vector<CurvePoint> curve;
    for (int number = 1; std::getline(in, line); ++number) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (number == 1) {
            if (line.rfind("strain,stress_pa", 0) != 0)
                throw PresetError(file, "line 1", "expected the header strain,stress_pa, found \"" + line + "\"");
            continue;
        }
        if (line.empty()) continue;
        double strain = 0.0, stress = 0.0;
        char rest = 0;
        if (std::sscanf(line.c_str(), "%lf,%lf%c", &strain, &stress, &rest) < 2 || (rest != 0 && rest != ',') ||
            !std::isfinite(strain) || !std::isfinite(stress))
            throw PresetError(file, "line " + std::to_string(number), "expected two finite numbers strain,stress_pa, found \"" + line + "\"");
        // The direction is set by the first point off zero strain.
        const double direction = curve.empty() ? 0.0 : curve.back().strain != 0.0 ? curve.back().strain : strain;
        if (!curve.empty() && (direction > 0.0 ? strain <= curve.back().strain : strain >= curve.back().strain))
            throw PresetError(file, "line " + std::to_string(number),
                              std::string("expected the strain to keep ") + (direction > 0.0 ? "increasing" : "decreasing") + ", found " +
                                  format_number(strain) + " after " + format_number(curve.back().strain));
        curve.push_back({strain, stress});
    }
    if (curve.size() < 3) throw PresetError(file, "", "expected at least 3 points, found " + std::to_string(curve.size()));
    return curve;
}

}  // namespace rockdem::workbench
