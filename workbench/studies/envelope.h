// The strength envelope of a biaxial family (test.confining as a list): the peak axial stress
// σ1 against σ3, fitted by Mohr–Coulomb and by Hoek–Brown for intact rock (s = 1).
#pragma once

#include "workbench/preset/parameters.h"
#include "workbench/preset/scenario.h"
#include "workbench/studies/sweep.h"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace rockdem::workbench {

struct EnvelopePoint {
    double confining = 0.0;    // σ3, Pa
    double peak_axial = 0.0;   // σ1 at the peak, Pa
    bool peaked = true;        // false: the largest σ1 came at test.max_strain, a lower bound (left out of the fits)
};

// σ1 = σ_c + q σ3 by least squares; q = (1 + sin φ)/(1 − sin φ), c = σ_c / (2 √q).
struct MohrCoulombFit {
    double unconfined_strength = 0.0;  // σ_c, Pa
    double slope = 0.0;                // q
    double cohesion = 0.0;             // c, Pa
    double friction_angle_deg = 0.0;   // φ
    double rms = 0.0;                  // Pa, of σ1
    double sigma1(double sigma3) const { return unconfined_strength + slope * sigma3; }
};

// σ1 = σ3 + σ_ci √(m σ3/σ_ci + 1), from (σ1 − σ3)² = σ_ci² + m σ_ci σ3 by least squares.
struct HoekBrownFit {
    double sigma_ci = 0.0;  // Pa
    double m = 0.0;
    double rms = 0.0;       // Pa, of σ1
    double sigma1(double sigma3) const;
};

struct Envelope {
    std::vector<EnvelopePoint> points;        // by σ3, the fitted ones and those without a peak
    std::vector<std::string> warnings;        // runs left out, a strength that does not grow with σ3
    MohrCoulombFit mohr_coulomb;
    std::optional<HoekBrownFit> hoek_brown;  // none where the fit gives no real σ_ci or a negative m
    std::string better;                       // "mohr_coulomb" or "hoek_brown": the smaller RMS
    std::size_t failed = 0;                   // runs of the family that failed (left out of the fits)
};

// Fits the points that peaked; needs two of them at distinct σ3.
Envelope fit_envelope(std::vector<EnvelopePoint> points);

// Runs every σ3 of `base` (a biaxial preset with several test.confining) into folder/member_N/
// as a sweep does, then writes envelope.csv, envelope.png (σ1 against σ3 with both fits, and
// the Mohr circles with the Mohr–Coulomb line), result.json and the report. Returns the envelope.
Envelope run_envelope(const Scenario& base, const std::string& preset, const std::vector<Assignment>& changes,
                      const std::filesystem::path& folder, bool quiet);

}  // namespace rockdem::workbench
