// Stresses in a packing around an opening (issue 45): Kirsch's elastic solution for a circular
// hole of radius a in an infinite plate under a uniform far-field stress (Kirsch 1898; Jaeger,
// Cook & Zimmerman, Fundamentals of Rock Mechanics, 4th ed., §8.4), and the packing's
// Love–Weber stresses (assembly.h's average_stress) sampled in circles and in annular
// sectors, in polar components about the opening's centre.
#pragma once

#include "sim/lab/excavation.h"
#include "sim/model/assembly.h"
#include "sim/packing/region.h"

#include <cstddef>
#include <vector>

namespace rockdem::sim {

// Components in the frame of the radial direction at `angle` (rad from x): rr radial, tt hoop.
struct PolarStress {
    double rr = 0.0, tt = 0.0, rt = 0.0;  // Pa, tension positive
};
PolarStress polar_components(const StressTensor& s, double angle);

// Kirsch: the stress at (r, angle) from the centre of a hole of radius a, far field `far`.
PolarStress kirsch_stress(const StressTensor& far, double a, double r, double angle);

// The principal stresses, most compressive first (tension positive: `major` is the lower), and
// the direction of the major one (rad from x, in (−π/2, π/2]).
struct PrincipalStress {
    double major = 0.0, minor = 0.0;
    double major_angle = 0.0;
};
PrincipalStress principal_stresses(const StressTensor& s);

// Love–Weber stress over the disk–disk contacts whose midpoint lies in the annular sector
// r ∈ [inner, outer] about (cx, cy) within `half_width` (rad) of `angle` or of angle + π,
// over the area of both sectors; `contacts` counts them.
StressTensor sector_stress(const Model& m, const AssemblyState& s, double cx, double cy, double inner, double outer, double angle,
                           double half_width, std::size_t* contacts = nullptr);
// Kirsch's stress averaged over the same two sectors (a polar quadrature, 64 × 64 points).
StressTensor kirsch_sector_average(const StressTensor& far, double a, double inner, double outer, double angle, double half_width);

// The stress of a packing sampled in circles of `radius` on a grid of `spacing` over the
// region (its rows shifted along by the golden ratio's multiples of the spacing), each circle at least `margin` inside it: their mean and standard deviation.
struct StressSamples {
    StressTensor mean, spread;  // Pa
    std::size_t samples = 0;
};
StressSamples sample_stress(const Model& m, const AssemblyState& s, const Region& region, double radius, double spacing, double margin);

}  // namespace rockdem::sim
