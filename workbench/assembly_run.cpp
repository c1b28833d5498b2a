#include "assembly_run.h"

#include "checkpoint.h"
#include "distribute.h"
#include "interrupt.h"
#include "version.h"

#include "figures.h"
#include "output_files.h"
#include "post_peak.h"
#include "preset_reader.h"
#include "report_common.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <iterator>
#include <numbers>
#include <stdexcept>

namespace rockdem::workbench {

using nlohmann::json;

namespace {

using Pairs = std::vector<std::pair<std::int32_t, std::int32_t>>;

// Refuses a perturbation that pushes two disks more than the mean radius into each other:
// such a pair is no longer two grains.
void check_overlaps(const Scenario& scenario, int index, const sim::Disks& disks) {
    double mean_radius = 0.0;
    for (double r : disks.radius) mean_radius += r;
    mean_radius /= double(disks.size());
    for (const auto& [i, j] : sim::find_bond_pairs(disks, 0.0)) {
        const double overlap = disks.radius[i] + disks.radius[j] - std::hypot(disks.x[j] - disks.x[i], disks.y[j] - disks.y[i]);
        if (overlap <= mean_radius) continue;
        throw PresetError(scenario.file, "specimen.amplitude",
                          "expected a perturbation that leaves no two disks overlapping by more than R; configuration " +
                              std::to_string(index) + " (seed " + std::to_string(scenario.specimen.perturbation.seed + std::uint64_t(index)) +
                              ") moves disks " + std::to_string(i) + " and " + std::to_string(j) + " " + format_number(std::round(overlap / mean_radius * 100.0) / 100.0) +
                              " R into each other (amplitude " + format_number(scenario.specimen.perturbation.amplitude) +
                              ", radius_scatter " + format_number(scenario.specimen.perturbation.radius_scatter) + "): lower them");
    }
}

// The crack statistics' bands of height, bottom up.
constexpr int crack_bands = 20;

std::size_t band_of(double y, double bottom, double top) {
    return std::size_t(std::clamp(int((y - bottom) / (top - bottom) * crack_bands), 0, crack_bands - 1));
}

}  // namespace

BuiltSpecimen build_specimen(const Scenario& scenario, int index) {
    const Specimen& spec = scenario.specimen;
    sim::LatticeSpec lattice;
    lattice.lattice = spec.lattice;
    lattice.columns = spec.columns;
    lattice.rows = spec.rows;
    lattice.radius = spec.radius;
    sim::Specimen specimen;
    if (spec.kind == SpecimenKind::random) {
        // The footprint of the lattice of the same columns × rows.
        sim::DepositionSpec deposition;
        deposition.width = 2.0 * spec.radius * spec.columns;
        deposition.height = 2.0 * spec.radius * spec.rows;
        deposition.mean_radius = spec.radius;
        deposition.radius_spread = spec.radius_spread;
        deposition.seed = spec.perturbation.seed + std::uint64_t(index);
        specimen = sim::deposit_packing(deposition);
    } else {
        specimen = sim::lattice_specimen(lattice);
    }
    double disc = 0.0;
    if (scenario.test.kind == TestKind::brazilian) {
        const double room = std::min(specimen.width, specimen.box_height);
        disc = scenario.test.diameter > 0.0 ? scenario.test.diameter : room;
        if (disc > room * (1.0 + 1e-9))
            throw PresetError(scenario.file, "test.diameter", "expected a disc the packing holds, at most " + format_number(room, "%.6g") +
                                                                  " m (the smaller of its width and height), found " + format_number(disc, "%.6g") + " m");
        if (disc < 20.0 * spec.radius)
            throw PresetError(scenario.file, "test.diameter", "expected a disc of 10 disk diameters at least (" + format_number(20.0 * spec.radius, "%.6g") +
                                                                  " m); the packing holds " + format_number(room, "%.6g") + " m: add columns and rows");
        sim::cut_disc(specimen, disc);
    }
    Pairs lattice_bonds;
    if (spec.kind == SpecimenKind::irregular) {
        lattice_bonds = sim::find_bond_pairs(specimen.disks, spec.bond_tolerance);
        sim::Perturbation p = spec.perturbation;
        p.seed += std::uint64_t(index);
        sim::perturb(specimen, p);
        check_overlaps(scenario, index, specimen.disks);
    }
    BuiltSpecimen built;
    built.porosity = sim::porosity(specimen);
    built.frame = {specimen.width, specimen.height};
    built.disc_diameter = disc;
    if (scenario.test.loading == Loading::platens) {
        // Every row is free; the platens touch the lowest and highest disk surfaces.
        sim::Disks& d = specimen.disks;
        double low = 1e300, high = -1e300;
        for (std::size_t k = 0; k < d.size(); ++k) {
            d.role[k] = sim::DiskRole::free;
            low = std::min(low, d.y[k] - d.radius[k]);
            high = std::max(high, d.y[k] + d.radius[k]);
        }
        built.assembly.walls = {{low, low, 1.0}, {high, high, -1.0}};
        built.frame.height = high - low;
    }
    if (disc > 0.0) {
        double solid = 0.0;
        for (double r : specimen.disks.radius) solid += std::numbers::pi * r * r;
        built.porosity = 1.0 - solid / (0.25 * std::numbers::pi * disc * disc);
        // σ = F/(L t) with L = π D/2 is the Brazilian tensile stress 2F/(π D t) at the disc's centre.
        built.frame.width = 0.5 * std::numbers::pi * disc;
    }
    built.row = specimen.row;
    built.assembly.disks = std::move(specimen.disks);
    built.assembly.thickness = spec.thickness;
    built.assembly.disks.set_mass(scenario.material.density, spec.thickness);
    Pairs bonds = sim::find_bond_pairs(built.assembly.disks, spec.bond_tolerance);
    if (spec.kind == SpecimenKind::irregular) {
        Pairs kept, gained, all;
        std::set_intersection(lattice_bonds.begin(), lattice_bonds.end(), bonds.begin(), bonds.end(), std::back_inserter(kept));
        std::set_difference(bonds.begin(), bonds.end(), lattice_bonds.begin(), lattice_bonds.end(), std::back_inserter(gained));
        built.bonds = {lattice_bonds.size(), lattice_bonds.size() - kept.size(), gained.size()};
        if (spec.keep_lattice_bonds) {
            std::set_union(lattice_bonds.begin(), lattice_bonds.end(), bonds.begin(), bonds.end(), std::back_inserter(all));
            bonds = std::move(all);
            built.bonds.lost = 0;
        }
    }
    for (const auto& [i, j] : bonds) built.assembly.contacts.add(built.assembly.disks, i, j, sim::ContactMode::bonded);
    return built;
}

namespace {

// The curve's measures in the loading sense, from its rows: E, the peak, the drop, Poisson's
// ratio over the modulus window, the largest kinetic ratio up to the peak.
void measure(AssemblyCurve& curve, const Scenario& scenario) {
    const double sign = loading_sign(scenario);
    const auto [strain, stress] = in_loading_sense(curve.result.rows, sign);
    sim::MetricsOptions options;
    options.drop_settle = 0.25;
    curve.metrics = sim::measure_curve(strain, stress, options);
    // Poisson's ratio over the modulus window: −dε_lat/dε_axial.
    const double peak = curve.metrics.peak_stress;
    std::vector<double> axial, lateral;
    curve.max_kinetic_ratio_to_peak = 0.0;
    for (std::size_t k = 0; k <= curve.metrics.peak_index && k < stress.size(); ++k) {
        if (stress[k] >= 0.1 * peak && stress[k] <= 0.4 * peak) {
            axial.push_back(strain[k]);
            lateral.push_back(-sign * curve.result.rows[k].lateral_strain);
        }
        if (stress[k] >= 0.1 * peak) curve.max_kinetic_ratio_to_peak = std::max(curve.max_kinetic_ratio_to_peak, curve.result.rows[k].kinetic_ratio);
    }
    curve.poisson_ratio = sim::least_squares_slope(axial, lateral);
    if (scenario.test.kind == TestKind::brazilian) {
        // The curve is the centre's tensile stress against the platens' approach over D: its slope is no modulus.
        curve.metrics.young_modulus.reset();
        curve.poisson_ratio.reset();
    }
}

// Checkpoints between the steps of a run's tests, and the stop when it is interrupted.
class Checkpointing {
public:
    Checkpointing(const Scenario& scenario, const RunControl& control, const std::vector<AssemblyCurve>& done)
        : scenario_(scenario), control_(control), done_(done) {}

    // The saved state of configuration `index`, if the run resumes in it; it must be of the
    // specimen its preset builds.
    const sim::RunState* resumed(int index, const sim::Assembly& built) const {
        const AssemblyCheckpoint* c = control_.resume;
        if (!c || c->configuration != index) return nullptr;
        if (c->state.model != sim::model_fingerprint(built))
            throw std::runtime_error((control_.folder / checkpoint_file_name).string() +
                                     ": its state is not of the specimen its preset builds: it cannot be resumed");
        return &c->state;
    }

    // After each step: a checkpoint when one is due; true (the checkpoint written, the test
    // stopped) when the run is to stop here.
    bool after_step(sim::UniaxialTest& test, int index, const RunObserver& observer) {
        if (control_.folder.empty()) return false;
        const std::int64_t step = test.current().step;
        std::int64_t total = step;  // over the run's configurations
        for (const AssemblyCurve& c : done_) total += c.result.steps;
        const bool stop = interrupt_requested() || (control_.stop_after_steps > 0 && total >= control_.stop_after_steps);
        if (stop || (control_.checkpoint_every > 0 && step % control_.checkpoint_every == 0)) {
            AssemblyCheckpoint c{ROCKDEM_VERSION, ROCKDEM_GIT_COMMIT, scenario_.file, scenario_.document_text(), control_.checkpoint_every,
                                 index, done_, test.checkpoint(), observer.save && index == 0 ? observer.save() : std::string()};
            write_checkpoint(control_.folder, c);
        }
        if (!stop) return false;
        test.interrupt();
        interrupted_ = true;
        return true;
    }
    // After the configurations, in the runs that follow them (the other solver, the other
    // post-peak branch): an interrupt stops them without checkpoints of their own; the
    // checkpoint after the last configuration lets resume run them again. True if so.
    bool interrupted_after_configurations() {
        if (control_.folder.empty() || !interrupt_requested()) return false;
        write_checkpoint(control_.folder, {ROCKDEM_VERSION, ROCKDEM_GIT_COMMIT, scenario_.file, scenario_.document_text(), control_.checkpoint_every,
                                           std::int32_t(done_.size()), done_, sim::RunState{}, std::string()});
        interrupted_ = true;
        return true;
    }
    bool interrupted() const { return interrupted_; }
    const std::string& observer_state() const { return control_.resume->observer; }

private:
    const Scenario& scenario_;
    const RunControl& control_;
    const std::vector<AssemblyCurve>& done_;
    bool interrupted_ = false;
};

AssemblyCurve run_configuration(const Scenario& scenario, int index, const RunObserver& observer, const sim::SolverChoice& solver,
                                Checkpointing* checkpointing = nullptr) {
    BuiltSpecimen built = build_specimen(scenario, index);
    AssemblyCurve curve;
    curve.porosity = built.porosity;
    curve.disks = built.assembly.disks.size();
    curve.coordination = sim::coordination_number(built.assembly);
    curve.bonds = built.bonds;
    curve.disc_diameter = built.disc_diameter;
    const sim::Disks& d = built.assembly.disks;
    curve.extent = sim::initial_extent(d);
    curve.band_bonds.assign(crack_bands, 0);
    const sim::Contacts& bonds = built.assembly.contacts;
    for (std::size_t k = 0; k < bonds.size(); ++k)
        curve.band_bonds[band_of(0.5 * (d.y0[bonds.i[k]] + d.y0[bonds.j[k]]), curve.extent.bottom, curve.extent.top)]++;
    const sim::RunState* resumed = checkpointing ? checkpointing->resumed(index, built.assembly) : nullptr;
    if (resumed && observer.restore) observer.restore(checkpointing->observer_state());
    sim::UniaxialTest test(built.assembly, scenario.material.contact, solver, scenario.test.uniaxial, built.frame, observer.record, resumed);
    while (test.step()) {
        if (checkpointing && checkpointing->after_step(test, index, observer)) break;
        // The runs after the configurations have no checkpoints: an interrupt just stops them.
        if (!checkpointing && interrupt_requested()) {
            test.interrupt();
            break;
        }
    }
    curve.result = test.finish();
    if (observer.finish) observer.finish(built.assembly);
    const sim::Contacts& contacts = built.assembly.contacts;
    curve.contacts = contacts.size();
    for (const sim::ContactState& s : contacts.state) (s.mode == sim::ContactMode::frictional ? curve.frictional : curve.bonded)++;
    if (curve.result.first_crack.contact >= 0) {
        const std::int32_t c = curve.result.first_crack.contact;
        curve.first_crack_row = std::min(built.row[contacts.i[c]], built.row[contacts.j[c]]);
    }
    measure(curve, scenario);
    return curve;
}

std::optional<DiscCrack> disc_crack(const AssemblyCurve& c, bool tension_only) {
    for (const sim::Crack& crack : c.result.cracks) {
        if (tension_only && !crack.tension) continue;
        const double dx = crack.x - 0.5 * (c.extent.left + c.extent.right), dy = crack.y - 0.5 * (c.extent.bottom + c.extent.top);
        return DiscCrack{crack.step, std::hypot(dx, dy) / c.disc_diameter, std::atan2(std::abs(dx), std::abs(dy)) * 180.0 / std::numbers::pi,
                         crack.tension};
    }
    return std::nullopt;
}

// A Brazilian configuration's strength 2F_max/(π D t) and where it began to crack.
BrazilianMeasures brazilian_measures(const AssemblyCurve& c, const Scenario& scenario) {
    return {c.disc_diameter, c.metrics.peak_stress, disc_crack(c, false), disc_crack(c, true), peaked_before_max_strain(c.metrics, scenario)};
}

json disc_crack_json(const std::optional<DiscCrack>& c) {
    if (!c) return nullptr;
    return {{"step", c->step}, {"distance_from_centre_over_d", c->distance_over_diameter},
            {"angle_from_loaded_diameter_deg", c->angle_from_loaded_diameter_deg}, {"mode", c->tension ? "tension" : "shear"}};
}

json crack_json(const CrackStatistics& s) {
    json band = nullptr;
    if (s.densest >= 0)
        band = {{"from_m", s.bottom + s.densest * s.band_height}, {"to_m", s.bottom + (s.densest + 1) * s.band_height}, {"fraction", s.densest_fraction}};
    return {{"tension", s.tension},
            {"shear", s.shear},
            {"along_height", {{"bottom_m", s.bottom}, {"band_height_m", s.band_height}, {"breaks", s.bands}, {"fraction_of_bonds_broken", s.density}}},
            {"densest_band", band}};
}

BiaxialMeasures biaxial_measures(const AssemblyCurve& c, double confining) {
    BiaxialMeasures b;
    const sim::UniaxialResult& r = c.result;
    b.confining = confining;
    b.peak_axial_stress = c.metrics.peak_stress + confining;
    b.volumetric_strain_at_peak = r.peak.strain + r.peak.lateral_strain;
    const sim::Confinement& f = r.confinement;
    b.confinement_steps = f.steps;
    b.confinement_axial_strain = f.axial_strain;
    b.confinement_lateral_strain = f.lateral_strain;
    b.confinement_unbalanced_ratio = f.unbalanced_ratio;
    b.confinement_settled = f.settled;
    if (confining <= 0.0) return b;
    double before = 0.0, after = 0.0;
    std::size_t n_before = 0, n_after = 0;
    for (const sim::MacroRow& row : r.rows) {
        const double off = (row.confining - confining) / confining;
        b.held_max_pct = std::max(b.held_max_pct, 100.0 * std::abs(off));
        if (row.step <= r.peak.step) {
            before += off * off;
            ++n_before;
        } else {
            after += off * off;
            ++n_after;
        }
    }
    b.held_rms_to_peak_pct = n_before ? 100.0 * std::sqrt(before / double(n_before)) : 0.0;
    b.held_rms_after_peak_pct = n_after ? 100.0 * std::sqrt(after / double(n_after)) : 0.0;
    return b;
}

json biaxial_json(const BiaxialMeasures& b) {
    return {{"confining_pa", b.confining},
            {"peak_axial_stress_pa", b.peak_axial_stress},
            {"peak_deviatoric_stress_pa", b.peak_axial_stress - b.confining},
            {"volumetric_strain_at_peak", optional_number(b.volumetric_strain_at_peak)},
            {"confining_held", {{"rms_to_peak_pct", b.held_rms_to_peak_pct}, {"rms_after_peak_pct", b.held_rms_after_peak_pct}, {"max_pct", b.held_max_pct}}},
            {"confinement", {{"steps", b.confinement_steps}, {"axial_strain", b.confinement_axial_strain}, {"lateral_strain", b.confinement_lateral_strain},
                             {"unbalanced_force_ratio", b.confinement_unbalanced_ratio}, {"settled", b.confinement_settled}}}};
}

json configuration_json(const AssemblyCurve& c, const Scenario& scenario) {
    const double sign = loading_sign(scenario);
    const sim::CurveMetrics& m = c.metrics;
    const sim::FirstCrack& crack = c.result.first_crack;
    const sim::MacroRow& last = c.result.rows.back();
    json first_crack = nullptr;
    if (crack.step >= 0)
        first_crack = {{"step", crack.step}, {"strain", sign * crack.strain}, {"x_m", crack.x}, {"y_m", crack.y},
                       {"between_rows", {c.first_crack_row, c.first_crack_row + 1}},
                       {"mode", crack.tension ? "tension" : "shear"}};
    json j = {
        {"young_modulus_pa", optional_number(m.young_modulus)},
        {"poisson_ratio", optional_number(c.poisson_ratio)},
        {"peak_stress_pa", m.peak_stress},
        {"strain_at_peak", m.strain_at_peak},
        {"post_peak_drop_fraction", optional_number(m.drop_fraction)},
        {"post_peak_slope_pa", optional_number(m.post_peak_slope)},
        {"final_stress_fraction", m.final_fraction},
        {"broken_tension", last.broken_tension},
        {"broken_shear", last.broken_shear},
        {"yielded", last.yielded},
        {"first_crack", first_crack},
        {"max_kinetic_ratio_to_peak", c.max_kinetic_ratio_to_peak},
        {"disks", c.disks},
        {"contacts", c.contacts},
        {"contacts_by_kind", {{"bonded", c.bonded}, {"frictional", c.frictional}}},
        {"coordination_number", c.coordination},
        {"bonds", {{"lattice", c.bonds.lattice}, {"lost", c.bonds.lost}, {"gained", c.bonds.gained}}},
        {"porosity", c.porosity},
        {"time_step_s", c.result.time_step},
        {"newton_iterations", c.result.newton_iterations},
        {"factorizations", c.result.factorizations},
        {"multigrid_builds", c.result.multigrid_builds},
        {"relaxation_steps", c.result.relaxation_steps},
        {"steps", c.result.steps},
        {"stopped_because", c.result.stopped_because},
    };
    if (scenario.test.kind == TestKind::biaxial) j["biaxial"] = biaxial_json(biaxial_measures(c, scenario.test.uniaxial.confining));
    j["cracks"] = crack_json(crack_statistics(c));
    if (scenario.test.kind == TestKind::brazilian) {
        const BrazilianMeasures b = brazilian_measures(c, scenario);
        j["brazilian"] = {{"diameter_m", b.diameter}, {"brazilian_strength_pa", b.strength}, {"peaked", b.peaked},
                          {"first_crack", disc_crack_json(b.first_crack)}, {"first_tension_crack", disc_crack_json(b.first_tension_crack)}};
    }
    return j;
}

}  // namespace

bool peaked_before_max_strain(const sim::CurveMetrics& metrics, const Scenario& scenario) {
    return metrics.strain_at_peak < 0.999 * scenario.test.uniaxial.max_strain;
}

CrackStatistics crack_statistics(const AssemblyCurve& curve) {
    CrackStatistics s;
    s.bottom = curve.extent.bottom;
    s.band_height = (curve.extent.top - curve.extent.bottom) / crack_bands;
    s.bands.assign(crack_bands, 0);
    for (const sim::Crack& c : curve.result.cracks) {
        (c.tension ? s.tension : s.shear)++;
        s.bands[band_of(c.y, curve.extent.bottom, curve.extent.top)]++;
    }
    // Per band's bonds, so that bands holding more contacts (a lattice's rows against its bands) do not look more cracked.
    for (std::size_t b = 0; b < s.bands.size(); ++b)
        s.density.push_back(b < curve.band_bonds.size() && curve.band_bonds[b] > 0 ? double(s.bands[b]) / double(curve.band_bonds[b]) : 0.0);
    if (curve.result.cracks.empty()) return s;
    s.densest = std::int32_t(std::max_element(s.density.begin(), s.density.end()) - s.density.begin());
    s.densest_fraction = double(s.bands[std::size_t(s.densest)]) / double(curve.result.cracks.size());
    return s;
}

std::string cracks_csv(const AssemblyRun& run) {
    std::string csv = "configuration,contact,step,strain,mode,x_m,y_m\n";
    for (std::size_t k = 0; k < run.configurations.size(); ++k)
        for (const sim::Crack& c : run.configurations[k].result.cracks)
            csv += std::to_string(k) + ',' + std::to_string(c.contact) + ',' + std::to_string(c.step) + ',' + format_number(c.strain) + ',' +
                   (c.tension ? "tension" : "shear") + ',' + format_number(c.x) + ',' + format_number(c.y) + '\n';
    return csv;
}

void check_packings(const Scenario& scenario) {
    if (scenario.specimen.kind != SpecimenKind::irregular && scenario.test.kind != TestKind::brazilian) return;
    for (int k = 0; k < scenario.specimen.configurations; ++k) build_specimen(scenario, k);
}

namespace {

std::string encoded(const AssemblyCurve& curve) {
    sim::ByteWriter out;
    write_curve(out, curve);
    return out.bytes();
}

// The curve a configuration task sent back, measured as `scenario` measures it.
AssemblyCurve decoded(const std::string& value, const Scenario& scenario) {
    sim::ByteReader in(value);
    AssemblyCurve curve = read_curve(in);
    measure(curve, scenario);
    return curve;
}

// Every configuration, then the solver comparison and the other post-peak branch, as tasks: over
// the ranks of an MPI job, else one after another here. No checkpoints; configuration 0 runs
// here, under `observer`.
AssemblyRun run_as_tasks(const Scenario& scenario, const RunObserver& observer) {
    const int configurations = scenario.specimen.configurations;
    std::vector<Task> tasks;
    for (int k = 0; k < configurations; ++k) tasks.push_back(configuration_task(scenario, k, false));
    if (scenario.solver.compare) tasks.push_back(configuration_task(scenario, 0, true));
    const std::optional<Scenario> other_branch =
        scenario.output.post_peak_branches ? std::optional<Scenario>(other_post_peak_branch_scenario(scenario)) : std::nullopt;
    if (other_branch) tasks.push_back(configuration_task(*other_branch, 0, false));
    const FirstTask first = [&] { return encoded(run_configuration(scenario, 0, observer, solver_choice(scenario))); };
    const std::vector<TaskOutcome> outcomes = run_tasks(tasks, {}, observer.record || observer.finish ? first : FirstTask{});
    throw_first_error(outcomes, [](std::size_t) { return std::string(); });
    if (interrupt_requested()) throw std::runtime_error("interrupted (a run spread over MPI ranks keeps no checkpoint)");
    AssemblyRun run;
    for (int k = 0; k < configurations; ++k) {
        run.configurations.push_back(decoded(outcomes[k].value, scenario));
        run.wall_time_s += outcomes[k].seconds;
    }
    std::size_t next = std::size_t(configurations);
    if (scenario.solver.compare) {
        run.comparison.push_back(decoded(outcomes[next].value, scenario));
        run.comparison_wall_time_s = outcomes[next++].seconds;
    }
    if (other_branch) {
        run.other_branch.push_back(decoded(outcomes[next].value, *other_branch));
        run.micromodel = micromodel_of_square_packing(scenario);
    }
    return run;
}

}  // namespace

Task configuration_task(const Scenario& scenario, int index, bool other_solver) {
    sim::ByteWriter out;
    out.put(std::string_view(scenario.file));
    out.put(std::string_view(scenario.document_text()));
    out.put(std::int32_t(index));
    out.put(std::uint8_t(other_solver));
    return {"configuration", out.bytes(), {}};
}

std::string run_configuration_task(const std::string& input) {
    sim::ByteReader in(input);
    std::string file, document;
    in.get(file);
    in.get(document);
    const int index = in.get<std::int32_t>();
    const bool other = in.get<std::uint8_t>() != 0;
    Scenario scenario = parse_scenario(file, document);
    scenario.file = file;
    return encoded(run_configuration(scenario, index, RunObserver{}, solver_choice(scenario, other)));
}

std::vector<AssemblyRun> run_assemblies(const std::vector<Scenario>& scenarios) {
    std::vector<Task> tasks;
    std::vector<std::size_t> owner;  // the scenario of each task
    for (std::size_t s = 0; s < scenarios.size(); ++s) {
        check_packings(scenarios[s]);
        for (int k = 0; k < scenarios[s].specimen.configurations; ++k) {
            tasks.push_back(configuration_task(scenarios[s], k, false));
            owner.push_back(s);
        }
    }
    const std::vector<TaskOutcome> outcomes = run_tasks(tasks);
    throw_first_error(outcomes, [](std::size_t) { return std::string(); });
    std::vector<AssemblyRun> runs(scenarios.size());
    for (std::size_t t = 0; t < tasks.size(); ++t) {
        runs[owner[t]].configurations.push_back(decoded(outcomes[t].value, scenarios[owner[t]]));
        runs[owner[t]].wall_time_s += outcomes[t].seconds;
    }
    return runs;
}

AssemblyRun run_assembly(const Scenario& scenario, const RunObserver& observer, const RunControl& control) {
    check_packings(scenario);
    // Checkpoints need the configurations in order in one process: elsewhere they are tasks.
    const bool checkpointed = !control.folder.empty() && (cluster_ranks() == 1 || control.resume || control.checkpoint_every > 0 ||
                                                           control.stop_after_steps > 0);
    if (!checkpointed) {
        AssemblyRun run = run_as_tasks(scenario, observer);
        run.folder = control.folder.string();
        return run;
    }
    const auto start = std::chrono::steady_clock::now();
    AssemblyRun run;
    run.folder = control.folder.string();
    int first = 0;
    if (control.resume) {
        run.configurations = control.resume->done;
        for (AssemblyCurve& c : run.configurations) measure(c, scenario);
        first = control.resume->configuration;
    }
    Checkpointing checkpointing(scenario, control, run.configurations);
    for (int k = first; k < scenario.specimen.configurations && !checkpointing.interrupted(); ++k)
        run.configurations.push_back(run_configuration(scenario, k, k == 0 ? observer : RunObserver{}, solver_choice(scenario), &checkpointing));
    run.interrupted = checkpointing.interrupted();
    const auto end = std::chrono::steady_clock::now();
    run.wall_time_s = std::chrono::duration<double>(end - start).count();
    if (run.interrupted) return run;  // the comparison and the other branch need the whole run
    if (scenario.solver.compare) {
        run.comparison.push_back(run_configuration(scenario, 0, RunObserver{}, solver_choice(scenario, true)));
        run.comparison_wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - end).count();
    }
    if (scenario.output.post_peak_branches) {
        const Scenario other = other_post_peak_branch_scenario(scenario);
        run.other_branch.push_back(run_configuration(other, 0, RunObserver{}, solver_choice(other)));
        run.micromodel = micromodel_of_square_packing(scenario);
    }
    if (checkpointing.interrupted_after_configurations()) {
        // What the interrupt cut short is dropped: the outputs are those of the configurations.
        run.comparison.clear();
        run.other_branch.clear();
        run.micromodel.clear();
        run.interrupted = true;
    }
    return run;
}

std::string other_solver(const Scenario& scenario) { return scenario.solver.kind == SolverKind::implicit ? "explicit" : "implicit"; }

CurveComparison compare_curves(const AssemblyCurve& reference, const AssemblyCurve& other, double sign) {
    // The other curve up to its peak, where strain grows with the load: interpolated linearly.
    std::vector<double> strain, stress;
    for (const sim::MacroRow& r : other.result.rows) {
        if (r.step > other.result.peak.step) break;
        if (!strain.empty() && sign * r.strain <= strain.back()) continue;
        strain.push_back(sign * r.strain);
        stress.push_back(sign * r.stress);
    }
    CurveComparison out;
    const double peak = reference.metrics.peak_stress;
    for (const sim::MacroRow& r : reference.result.rows) {
        if (r.step > reference.result.peak.step) break;
        const std::optional<double> interpolated = interpolate(strain, stress, sign * r.strain);
        if (!interpolated) continue;
        out.max_pre_peak_difference = std::max(out.max_pre_peak_difference, std::abs(*interpolated - sign * r.stress) / peak);
        ++out.compared_rows;
    }
    return out;
}

std::optional<double> interpolate(const std::vector<double>& x, const std::vector<double>& y, double at) {
    const auto above = std::upper_bound(x.begin(), x.end(), at);
    if (above == x.begin() || above == x.end()) return std::nullopt;
    const std::size_t k = std::size_t(above - x.begin());
    const double w = (at - x[k - 1]) / (x[k] - x[k - 1]);
    return y[k - 1] + w * (y[k] - y[k - 1]);
}

std::string assembly_curve_csv(const AssemblyRun& run) {
    std::string csv =
        "step,time_s,strain,stress_pa,lateral_strain,kinetic_energy_ratio,unbalanced_force_ratio,yielded,softened,"
        "broken_tension,broken_shear,reclosed,configuration,control,newton_iterations,unstable_contacts,confining_stress_pa,"
        "volumetric_strain\n";
    for (std::size_t c = 0; c < run.configurations.size(); ++c) {
        for (const sim::MacroRow& r : run.configurations[c].result.rows) {
            csv += std::to_string(r.step) + ',' + format_number(r.time) + ',' + format_number(r.strain) + ',' +
                   format_number(r.stress) + ',' + format_number(r.lateral_strain) + ',' + format_number(r.kinetic_ratio) + ',' +
                   format_number(r.unbalanced_ratio) + ',' + std::to_string(r.yielded) + ',' + std::to_string(r.softened) + ',' +
                   std::to_string(r.broken_tension) + ',' + std::to_string(r.broken_shear) + ',' + std::to_string(r.reclosed) +
                   ',' + std::to_string(c) + ',' + sim::path_control_name(r.control) + ',' + std::to_string(r.iterations) + ',' +
                   std::to_string(r.unstable) + ',' + format_number(r.confining) + ',' + format_number(r.strain + r.lateral_strain) + '\n';
        }
    }
    return csv;
}

namespace {

Measures configuration_measures(const AssemblyCurve& c) {
    Measures m = curve_measures(c.metrics);
    m.poisson_ratio = c.poisson_ratio;
    m.coordination_number = c.coordination;
    m.broken_tension = c.result.rows.back().broken_tension;
    m.broken_shear = c.result.rows.back().broken_shear;
    m.bonds_gained = std::int64_t(c.bonds.gained);
    m.bonds_lost = std::int64_t(c.bonds.lost);
    return m;
}

BranchMeasures branch_measures(const AssemblyCurve& c, const std::vector<sim::MicroRow>& micromodel, double sign, std::string solver) {
    return {std::move(solver), c.metrics.peak_stress, c.metrics.final_fraction,
            100.0 * max_difference_to_micromodel(c.result.rows, micromodel, sign), c.metrics.drop_fraction, c.result.rows.back().broken_tension};
}

json branch_json(const BranchMeasures& b) {
    return {{"solver", b.solver},
            {"peak_stress_pa", b.peak_stress},
            {"post_peak_drop_fraction", optional_number(b.drop_fraction)},
            {"final_stress_fraction", b.final_fraction},
            {"max_difference_to_micromodel_pct", b.max_difference_to_micromodel_pct},
            {"broken_tension", b.broken_tension}};
}

}  // namespace

RunSummary summarize(const Scenario& scenario, const AssemblyRun& run) {
    const double sign = loading_sign(scenario);
    const AssemblyCurve& first = run.configurations.front();
    RunSummary s;
    for (const AssemblyCurve& c : run.configurations) s.configurations.push_back(configuration_measures(c));
    s.measures = s.configurations.front();
    if (run.configurations.size() > 1) {
        // The means stand for the packing; the other measures stay configuration 0's.
        const auto mean = [&](const std::string& key) -> std::optional<double> {
            std::vector<double> values;
            for (const Measures& m : s.configurations)
                if (const std::optional<double> v = m.value(key)) values.push_back(*v);
            s.statistics[key] = statistics(values);
            return values.empty() ? std::nullopt : std::optional<double>(s.statistics[key].mean);
        };
        s.measures.curve.young_modulus = mean("young_modulus_pa");
        s.measures.curve.peak_stress = *mean("peak_stress_pa");
        s.measures.curve.strain_at_peak = *mean("strain_at_peak");
        s.measures.poisson_ratio = mean("poisson_ratio");
        s.measures.coordination_number = mean("coordination_number");
    }
    const sim::FirstCrack& crack = first.result.first_crack;
    if (crack.step >= 0) s.first_crack = FirstCrack{crack.step, sign * crack.strain, crack.x, crack.y, first.first_crack_row, crack.tension};
    s.disks = first.disks;
    s.contacts = first.contacts;
    for (const AssemblyCurve& c : run.configurations) s.steps += c.result.steps;
    s.wall_time_s = run.wall_time_s;
    s.time_step_s = first.result.time_step;
    if (!run.comparison.empty()) {
        // Configuration 0 by both solvers: the ratios are this preset's solver over the other.
        const AssemblyCurve& other = run.comparison.front();
        SolverComparison c;
        c.solver = other_solver(scenario);
        c.other = configuration_measures(other);
        c.wall_time_s = run.comparison_wall_time_s;
        c.wall_time_ratio = run.wall_time_s / double(run.configurations.size()) / run.comparison_wall_time_s;
        c.peak_stress_ratio = first.metrics.peak_stress / other.metrics.peak_stress;
        if (first.metrics.young_modulus && other.metrics.young_modulus) c.young_modulus_ratio = *first.metrics.young_modulus / *other.metrics.young_modulus;
        c.max_pre_peak_difference_pct = 100.0 * compare_curves(other, first, sign).max_pre_peak_difference;
        s.comparison = c;
    }
    if (!run.micromodel.empty()) {
        const LoadingCurve curve = in_loading_sense(run.micromodel, sign);
        const sim::CurveMetrics micro = sim::measure_curve(curve.strain, curve.stress, {});
        PostPeakBranches b;
        b.micromodel_peak_stress = micro.peak_stress;
        b.micromodel_drop_fraction = micro.drop_fraction;
        b.branches[kind_name(scenario.test.post_peak)] = branch_measures(first, run.micromodel, sign, kind_name(scenario.solver.kind));
        b.branches[other_post_peak_branch_name(scenario)] = branch_measures(run.other_branch.front(), run.micromodel, sign, "implicit");
        s.post_peak_branches = b;
    }
    if (scenario.test.kind == TestKind::biaxial) s.biaxial = biaxial_measures(first, scenario.test.uniaxial.confining);
    s.cracks = crack_statistics(first);
    if (scenario.test.kind == TestKind::brazilian) {
        // Configuration 0's cracks, the configurations' mean strength.
        s.brazilian = brazilian_measures(first, scenario);
        s.brazilian->strength = s.measures.curve.peak_stress;
        s.brazilian->peaked = peaked_before_max_strain(s.measures.curve, scenario);
    }
    s.interrupted = run.interrupted;
    if (run.interrupted) s.resume_with = "rockdem resume " + run.folder;
    check_targets_and_provenance(s, scenario, scenario.solver.threads());
    return s;
}

std::string assembly_result_json(const Scenario& scenario, const AssemblyRun& run, const RunSummary& summary) {
    // One configuration: its measures at the top level. Several: their means, with the
    // statistics and each configuration listed.
    json result = configuration_json(run.configurations.front(), scenario);
    if (run.configurations.size() > 1) {
        json list = json::array();
        json stats = json::object();
        for (const auto& [key, st] : summary.statistics) {
            stats[key] = statistics_json(st);
            result[key] = optional_number(summary.measures.value(key));
        }
        for (const AssemblyCurve& c : run.configurations) list.push_back(configuration_json(c, scenario));
        result["configurations"] = list;
        result["statistics"] = stats;
    }
    result["steps"] = summary.steps;
    result["name"] = scenario.name;
    result["rock"] = scenario.material.rock;
    result["test"] = kind_name(scenario.test.kind);
    result["specimen"] = kind_name(scenario.specimen.kind);
    result["solver"] = kind_name(scenario.solver.kind);
    result["wall_time_s"] = summary.wall_time_s;
    if (summary.brazilian) result["brazilian_strength_pa"] = summary.brazilian->strength;
    if (const std::optional<SolverComparison>& s = summary.comparison) {
        json c = configuration_json(run.comparison.front(), scenario);
        c["solver"] = s->solver;
        c["wall_time_s"] = s->wall_time_s;
        c["wall_time_ratio"] = s->wall_time_ratio;
        c["peak_stress_ratio"] = s->peak_stress_ratio;
        if (s->young_modulus_ratio) c["young_modulus_ratio"] = *s->young_modulus_ratio;
        c["max_pre_peak_difference_pct"] = s->max_pre_peak_difference_pct;
        result["comparison"] = c;
    }
    if (const std::optional<PostPeakBranches>& b = summary.post_peak_branches) {
        // Which branch follows the micromodel: the paper's fig. 15 is the homogeneous one.
        json branches = {{"paper_shows", "homogeneous"},
                         {"micromodel", {{"peak_stress_pa", b->micromodel_peak_stress}, {"post_peak_drop_fraction", optional_number(b->micromodel_drop_fraction)}}}};
        for (const auto& [name, branch] : b->branches) branches[name] = branch_json(branch);
        result["post_peak_branches"] = branches;
    }
    if (summary.interrupted) {
        result["interrupted"] = true;
        result["resume_with"] = summary.resume_with;
    }
    add_targets_and_provenance(result, summary, scenario);
    return result.dump(2) + "\n";
}

RunSummary write_assembly_outputs(const Scenario& scenario, const AssemblyRun& run, const std::filesystem::path& folder) {
    write_assembly_plot(scenario, run, folder);
    write_cracks_plot(scenario, run.configurations.front(), folder / "cracks.png");
    write_file_atomically(folder / "preset.json", scenario.document_text() + "\n");
    write_file_atomically(folder / "curve.csv", assembly_curve_csv(run));
    write_file_atomically(folder / "cracks.csv", cracks_csv(run));
    RunSummary summary = summarize(scenario, run);
    write_file_atomically(folder / "result.json", assembly_result_json(scenario, run, summary));
    for (const AssemblyCurve& c : run.configurations) {
        if (c.result.stopped_because == sim::no_progress)
            throw std::runtime_error("the run stopped at step " + std::to_string(c.result.steps) + " with " + sim::no_progress +
                                     " (strain " + format_number(c.result.rows.back().strain, "%.6g") +
                                     "): a path the implicit solver cannot follow; try solver.kind explicit. What was recorded is in " +
                                     folder.string());
        if (c.result.non_finite_disk < 0) continue;
        throw std::runtime_error("the run went non-finite at step " + std::to_string(c.result.steps) + " (disk " +
                                 std::to_string(c.result.non_finite_disk) +
                                 "): the time step is too large for the contact stiffness (lower solver.safety) "
                                 "or a parameter is extreme; what was recorded is in " + folder.string());
    }
    return summary;
}

}  // namespace rockdem::workbench
