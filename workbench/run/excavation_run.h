// Running an excavation preset (test.kind "excavation"): the specimen of any shape, the
// in-situ stress installed on its outline and measured inside it, the excavation, and the
// measures around the opening — Kirsch's solution against the packing where the opening is a
// circle, the damage zone's extent and the notches' depth and direction.
#pragma once

#include "workbench/preset/scenario.h"
#include "sim/lab/excavation.h"
#include "sim/lab/opening_stress.h"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace rockdem::workbench {

// One point of a radial line from the opening's centre: the packing's stress in a circle there
// against Kirsch's at its centre, polar components.
struct ProfilePoint {
    double angle_deg = 0.0;      // of the line, from x
    double radius = 0.0;         // m from the centre
    sim::PolarStress measured, kirsch;
    std::size_t contacts = 0;
    double error = 0.0;          // max |measured − Kirsch| over the components / max |Kirsch component|
};

// The circular opening against Kirsch: the hoop stress in the first two rings of disks at the wall across σ1.
struct KirschComparison {
    double radius = 0.0;          // a, the excavation's, m
    double wall_radius = 0.0;     // the mean of |centre| − R over the disks at the wall, m (Kirsch's a here)
    double band = 0.0;            // the rings' width, m
    double wall_hoop = 0.0;       // Pa, the packing's σθθ over the rings (tension positive)
    double band_kirsch = 0.0;     // Pa, Kirsch's σθθ averaged over the same rings
    double wall_kirsch = 0.0;     // Pa, 3σ1 − σ3 (tension positive: the major's sign)
    std::size_t wall_contacts = 0;
    std::vector<ProfilePoint> profile;
    double profile_error_beyond_two_radii = 0.0;  // the largest error of the points at r ≥ 2a
};

// The damage: broken contacts and where, the notches' depth and direction.
struct DamageMeasures {
    std::size_t broken_tension = 0, broken_shear = 0;
    double depth = 0.0;           // m beyond the excavation's radius, of the farthest broken contact (circular openings)
    double notch_angle_deg = 0.0;  // the broken contacts' mean axis (directions doubled), from x, in (−90, 90]
    double notch_concentration = 0.0;  // the doubled directions' mean resultant length, 0 (none) … 1 (one line)
};

struct ExcavationRun {
    sim::ExcavationResult result;
    std::size_t disks_built = 0, contacts_built = 0, outline_disks = 0;
    std::vector<std::pair<std::string, std::size_t>> groups;  // specimen.groups: name, disks
    sim::StressSamples installed;   // inside the region under the in-situ stress, before the excavation
    double sample_radius = 0.0;     // m
    std::optional<KirschComparison> kirsch;
    DamageMeasures damage;
    double seconds = 0.0;
    double porosity = 0.0;
};

// `on_state` sees the assembly under the in-situ stress ("installed") and at the end ("final").
ExcavationRun run_excavation_test(const Scenario& scenario, const std::function<void(const sim::Assembly&, const std::string&)>& on_state = {});

}  // namespace rockdem::workbench
