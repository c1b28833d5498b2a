// Laboratory curves as CSV files: the one reader of `strain,stress_pa` files, for the
// calibration's target (--target-curve) and a preset's output.laboratory_curve alike.
#pragma once

#include <string>
#include <vector>

namespace rockdem::workbench {

struct CurvePoint {
    double strain = 0.0;  // tension positive
    double stress = 0.0;  // Pa
};

// A curve CSV with the header `strain,stress_pa` (tension positive), strains moving one way
// (increasing for traction, decreasing for compression), at least 3 points; refused
// (PresetError) with the file, the line and what was expected.
std::vector<CurvePoint> read_curve_csv(const std::string& file);

}  // namespace rockdem::workbench
