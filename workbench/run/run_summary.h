// What one run measured, typed: the printed summary, the report, sweeps and studies read it,
// and result.json is written from it (with the run's details) at the output edge
// (architecture.md, "The run path").
#pragma once

#include "workbench/preset/scenario.h"
#include "sim/lab/curve_metrics.h"
#include "sim/support/serialize.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace rockdem::workbench {

// The measures of one curve, in the loading sense (magnitudes).
struct Measures {
    sim::CurveMetrics curve;
    std::optional<double> poisson_ratio;                       // packings
    std::optional<double> coordination_number;                 // packings
    std::optional<std::int64_t> broken_tension, broken_shear;  // packings: contacts broken by the end
    std::optional<std::int64_t> bonds_gained, bonds_lost;      // packings: against the unperturbed lattice

    // By result.json key (target_keys() and poisson_ratio, coordination_number, broken_tension,
    // broken_shear); none where the measure has no value or is not one of this run's.
    std::optional<double> value(const std::string& key) const;
};

// result.json keys measured over several configurations, with their spread.
const std::vector<std::string>& statistics_keys();

// Mean, sample standard deviation and range of one measure over a packing's configurations.
struct Statistics {
    double mean = 0, deviation = 0, min = 0, max = 0;
    std::size_t count = 0;  // values it is taken over
};
Statistics statistics(const std::vector<double>& values);

struct FirstCrack {
    std::int64_t step = 0;
    double strain = 0.0;     // loading sense
    double x = 0.0, y = 0.0; // m
    std::int32_t lower_row = 0;  // between this row and the next
    bool tension = true;     // else shear
};

struct TargetCheck {
    double target = 0.0;
    std::optional<double> measured, error_pct;
};

struct Provenance {
    std::string rockdem_version, git_commit, preset_file, preset_hash, machine;
    int threads = 1;
};

// solver.compare: configuration 0 by the other solver, and this preset's solver over it.
struct SolverComparison {
    std::string solver;
    Measures other;
    double wall_time_s = 0.0, wall_time_ratio = 0.0, peak_stress_ratio = 0.0;
    std::optional<double> young_modulus_ratio;
    double max_pre_peak_difference_pct = 0.0;
};

// output.post_peak_branches: each branch against the micromodel of the square packing's law.
struct BranchMeasures {
    std::string solver;
    double peak_stress = 0.0, final_fraction = 0.0, max_difference_to_micromodel_pct = 0.0;
    std::optional<double> drop_fraction;
    std::int64_t broken_tension = 0;
};
struct PostPeakBranches {
    std::map<std::string, BranchMeasures> branches;  // "homogeneous", "localized"
    double micromodel_peak_stress = 0.0;
    std::optional<double> micromodel_drop_fraction;
};

// The breaks of a packing's test (configuration 0's): by mode, and counted in bands of the
// specimen's height, bottom up.
struct CrackStatistics {
    std::int64_t tension = 0, shear = 0;
    double bottom = 0.0, band_height = 0.0;  // m
    std::vector<std::int64_t> bands;         // breaks whose contact point lies in each band
    std::vector<double> density;             // of each band's bonds, the fraction broken
    std::int32_t densest = -1;               // the band of the largest density (−1: no breaks)
    double densest_fraction = 0.0;           // its share of all breaks
};

// Where a crack of a Brazilian disc began, from its centre.
struct DiscCrack {
    std::int64_t step = 0;
    double distance_over_diameter = 0.0;  // r / D
    double angle_from_loaded_diameter_deg = 0.0;  // 0: on the vertical diameter, 90: on the horizontal one
    bool tension = true;
};

// A Brazilian test: σ_t = 2 F_max/(π D t), and where cracking began (configuration 0's).
struct BrazilianMeasures {
    double diameter = 0.0;  // D, m
    double strength = 0.0;  // Pa (the configurations' mean)
    std::optional<DiscCrack> first_crack, first_tension_crack;
    bool peaked = true;     // false: the largest force came at test.max_strain, so the strength is a lower bound
};

// A biaxial test: the confinement, and how closely the sides held σ3 (configuration 0's).
struct BiaxialMeasures {
    double confining = 0.0;               // σ3, Pa
    double peak_axial_stress = 0.0;       // σ1 at the peak, Pa (compression positive)
    // |σ3 held − σ3| / σ3 over the recorded rows of the axial loading, %.
    double held_rms_to_peak_pct = 0.0, held_rms_after_peak_pct = 0.0, held_max_pct = 0.0;
    std::optional<double> volumetric_strain_at_peak;  // ε_axial + ε_lateral from the confined state (tension positive)
    std::int64_t confinement_steps = 0;
    double confinement_axial_strain = 0.0, confinement_lateral_strain = 0.0, confinement_unbalanced_ratio = 0.0;
    bool confinement_settled = false;
};

struct ShearCurve {
    double normal_stress = 0.0;  // p, Pa
    Measures measures;
};

struct RunSummary {
    // Configuration 0's measures; with several configurations the statistics_keys() are their means.
    Measures measures;
    std::vector<Measures> configurations;     // packings: each configuration's
    std::map<std::string, Statistics> statistics; // several configurations: by result.json key
    std::vector<ShearCurve> shear_curves;     // micromodel shear: one per p
    std::optional<FirstCrack> first_crack;    // configuration 0's
    std::size_t disks = 2, contacts = 1;
    std::int64_t steps = 0;
    double wall_time_s = 0.0;
    std::optional<double> time_step_s;        // explicit packings
    std::map<std::string, TargetCheck> targets;  // the preset's targets against the measures
    std::optional<SolverComparison> comparison;
    std::optional<PostPeakBranches> post_peak_branches;
    std::optional<BiaxialMeasures> biaxial;
    std::optional<CrackStatistics> cracks;    // packings
    std::optional<BrazilianMeasures> brazilian;
    std::vector<std::string> warnings;        // the preset's (Scenario::warnings)
    bool interrupted = false;
    std::string resume_with;                  // interrupted: the command that continues the run
    Provenance provenance;
};

// The measures of a curve's metrics alone (the micromodel's).
Measures curve_measures(const sim::CurveMetrics& metrics);

// The preset's targets against `measures`, and where and how the run ran: filled in `summary`.
void check_targets_and_provenance(RunSummary& summary, const Scenario& scenario, int threads);

// result.json pieces every run writes: targets, targets_source, warnings, provenance and the preset.
void add_targets_and_provenance(nlohmann::json& result, const RunSummary& summary, const Scenario& scenario);
nlohmann::json statistics_json(const Statistics& s);  // mean, standard_deviation, min, max, count

// Every field, as a rank of an MPI job sends a run's summary to rank 0 (distribute.h).
std::string summary_bytes(const RunSummary& summary);
RunSummary summary_from_bytes(sim::ByteReader& in);

}  // namespace rockdem::workbench
