// A validated preset: material, specimen, test, output and targets (architecture.md,
// "Data flow"). Built only through load_scenario/parse_scenario, which refuse bad input.
#pragma once

#include "workbench/preset/curve_file.h"
#include "sim/law/contact_choice.h"
#include "sim/law/contact_law.h"
#include "sim/lab/curve_metrics.h"
#include "sim/packing/deposition.h"
#include "sim/solvers/explicit/explicit_solver.h"
#include "sim/lab/micromodel.h"
#include "sim/packing/packing.h"
#include "sim/lab/uniaxial_test.h"
#include "sim/lab/vessel_release.h"
#include "sim/lab/excavation.h"
#include "sim/packing/region.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace rockdem::workbench {

// The kinds a preset names, typed; kind_name() gives the preset's word (result.json, reports).
enum class SpecimenKind : std::uint8_t { micromodel, square, hexagonal, irregular, random, genesis };
enum class TestKind : std::uint8_t { traction, compression, cyclic_traction, shear, biaxial, brazilian, excavation };
enum class SolverKind : std::uint8_t { explicit_dem, implicit };
enum class Loading : std::uint8_t { grips, platens };      // gripped end rows | rigid frictional walls
enum class Lateral : std::uint8_t { free, fixed };         // grips free to move sideways (lubricated) or not
enum class PostPeak : std::uint8_t { localized, homogeneous };  // dynamics pick the crack | the symmetric branch (implicit)

// The preset words of a kind, in enum order (specialized for each kind above and sim::Lattice).
template <class Kind>
const std::vector<std::string>& kind_names();
template <> const std::vector<std::string>& kind_names<SpecimenKind>();
template <> const std::vector<std::string>& kind_names<TestKind>();
template <> const std::vector<std::string>& kind_names<SolverKind>();
template <> const std::vector<std::string>& kind_names<Loading>();
template <> const std::vector<std::string>& kind_names<Lateral>();
template <> const std::vector<std::string>& kind_names<PostPeak>();
template <> const std::vector<std::string>& kind_names<sim::Lattice>();
template <> const std::vector<std::string>& kind_names<sim::LawKind>();

template <class Kind>
const std::string& kind_name(Kind kind) {
    return kind_names<Kind>()[std::size_t(kind)];
}

// The kind a preset word names (one of kind_names<Kind>(), as the reader has checked).
template <class Kind>
Kind kind_named(const std::string& word) {
    const std::vector<std::string>& names = kind_names<Kind>();
    for (std::size_t k = 0; k < names.size(); ++k)
        if (names[k] == word) return Kind(k);
    throw std::invalid_argument("\"" + word + "\" names no kind");
}

struct Material {
    std::string rock;
    double density = 2500.0;  // kg/m³
    sim::LawKind law = sim::LawKind::nardin;  // which block below the contacts follow
    sim::ContactParams contact;               // the paper's law (material.*)
    sim::ParallelBondParams parallel_bond;    // Potyondy & Cundall's (material.parallel_bond.*)
};

struct Specimen {
    SpecimenKind kind = SpecimenKind::square;
    double radius = 0.5e-3;   // m
    double thickness = 1.0;   // m
    // Assemblies:
    int columns = 25, rows = 50;
    sim::Lattice lattice = sim::Lattice::square;  // the regular packing an irregular one perturbs
    double bond_tolerance = 0.1;      // bond pairs whose gap is below this × R̄
    bool keep_lattice_bonds = false;  // irregular: also every bond of the unperturbed lattice, whatever its new gap
    sim::Perturbation perturbation;   // irregular: amplitude, fraction, radius scatter, seed
    int configurations = 1;           // irregular, random: seeds seed, seed + 1, … (paper §7 uses five)
    double radius_spread = 0.3;       // random, genesis: radii uniform in R × [1 − spread, 1 + spread]
    // genesis (PFC's material genesis in a vessel columns × 2R wide and rows × 2R high):
    double initial_porosity = 0.08;   // n_0, the vessel filled at full size
    double isotropic_stress = 0.1e6;  // σ_0 installed, Pa
    int floater_contacts = 3;         // n_f
    std::int64_t release_max_steps = sim::vessel_release_max_steps;  // the parallel bond's release from the vessel
    // Any shape (specimen.region): the packing, as large as the region's box, cut to the disks
    // it holds wholly (columns and rows then follow from the box); none: the packing's rectangle.
    std::optional<sim::Region> region;
    std::vector<sim::Polyline> cracks;  // notches and pre-existing cracks: no bond across them
    std::map<std::string, sim::Polygon> groups;  // named groups of disks, by the polygon their centres lie in

    bool is_assembly() const { return kind != SpecimenKind::micromodel; }
};

struct Solver {
    SolverKind kind = SolverKind::explicit_dem;  // assemblies; the micromodel has no solver
    sim::ExplicitSettings explicit_settings;  // explicit runs, and the implicit solver's relaxation jumps
    sim::ImplicitSettings implicit_settings;
    bool compare = false;          // also run the other solver on configuration 0 and compare
    int threads() const { return kind == SolverKind::implicit ? implicit_settings.threads : explicit_settings.threads; }
};

// One member of a sensitivity family: preset fields (material or specimen) set to values, with a label.
struct FamilyMember {
    std::string label;
    std::map<std::string, double> values;  // parameter path -> value
};

struct Family {
    std::string name;
    std::vector<FamilyMember> members;
};

struct Test {
    TestKind kind = TestKind::traction;
    sim::MicroProtocol protocol;             // the loading path (normal_stress set per entry below)
    std::vector<double> normal_stresses;     // shear: the family of p values, Pa
    double strain_rate = 1e-5;               // 1/s; sets the pseudo-time of a quasi-static test
    std::vector<Family> families;            // sensitivity analysis (paper §3)
    sim::UniaxialProtocol uniaxial;          // assemblies: grips, displacement control
    Lateral lateral = Lateral::free;
    Loading loading = Loading::grips;
    PostPeak post_peak = PostPeak::localized;
    double platen_friction = 0.7;            // Coulomb coefficient disk–platen (default: material.friction)
    std::vector<double> confining_stresses;  // biaxial: σ3 of each run, Pa (several: the family and its envelope)
    double diameter = 0.0;                   // brazilian: D, m (0: the largest disc the packing's footprint holds)
    // excavation: the in-situ stress installed by tractions on the region's outline, then the
    // excavation (the protocol's in_situ tension positive; the preset's compression positive).
    sim::ExcavationProtocol excavation;
    std::optional<sim::Point> opening_centre;  // a circular excavation's centre and radius, for Kirsch's solution
    double opening_radius = 0.0;
};

struct Output {
    long long record_every = 1;  // keep every n-th step in curve.csv (always the peak and the last)
    long long frames = 0;        // a frame every n steps (0: none)
    double magnification = 1.0;  // displacements drawn × this in frames
    std::string field = "axial_stress";  // disk colour: none | axial_stress | displacement | rotation | damage
    int frame_width = 1280, frame_height = 960;  // pixels of frames, key frames and plots
    std::string laboratory_curve;  // CSV (strain,stress_pa; tension positive) drawn over the curve plots
    std::vector<CurvePoint> laboratory;  // its points, read when the preset is loaded
    bool post_peak_branches = false;  // square packings: also the other post-peak branch and the micromodel (post_peak.png)
    bool vtk = false;  // packings: vtk/frame_NNNNN.vtp with every frame, vtk/key_*.vtp and vtk/run.pvd (ParaView)
};

struct Scenario {
    std::string file;            // where it came from, for messages
    std::string name, description, source;
    Material material;
    Specimen specimen;
    Test test;
    Solver solver;
    Output output;
    std::map<std::string, double> targets;  // result.json key -> laboratory value
    std::string targets_source;
    // Accepted values that make the run degenerate (a branch whose yield strength is floored at
    // zero from the first step): said on stderr, in result.json and in the report.
    std::vector<std::string> warnings;
    nlohmann::json document;     // the preset as it runs (after assignments)
    std::string document_text() const { return document.dump(2); }  // preset.json, without its final newline
};

// The solver the scenario's test runs with (`other`: the one it is compared with).
sim::SolverChoice solver_choice(const Scenario& scenario, bool other = false);
// The contact law of configuration `configuration`: the parallel bond's strengths are drawn from
// the configuration's seed (specimen.seed + configuration), as its packing is.
sim::ContactChoice contact_choice(const Scenario& scenario, int configuration);

// Compression, biaxial compression and the Brazilian test push; the other tests pull or shear.
bool compresses(TestKind kind);

// +1 when the test loads in tension (or positive shear), −1 in compression: the loading sense.
double loading_sign(const Scenario& scenario);

// A curve's strains and stresses (SI) in the loading sense: × loading_sign, so a compression
// test's curve is positive. Every measure and plot of a curve takes it this way.
struct LoadingCurve {
    std::vector<double> strain, stress;
};
template <class Row>
LoadingCurve in_loading_sense(const std::vector<Row>& rows, double sign) {
    LoadingCurve c;
    c.strain.reserve(rows.size());
    c.stress.reserve(rows.size());
    for (const Row& r : rows) {
        c.strain.push_back(sign * r.strain);
        c.stress.push_back(sign * r.stress);
    }
    return c;
}

// The measures of a curve (sim::CurveMetrics) as result.json names them: the keys a preset's
// `targets` and calibration's --target-metrics may use, and curve_metric() reads.
const std::vector<std::string>& target_keys();
std::optional<double> curve_metric(const sim::CurveMetrics& metrics, const std::string& key);  // none for an unknown key

// material.shear_pressure: the preset names of the readings of ñ's pressure, in enum order.
const std::vector<std::string>& shear_pressure_names();
sim::ShearPressure shear_pressure_reading(const std::string& name);  // name from that list
const std::string& shear_pressure_name(sim::ShearPressure reading);

}  // namespace rockdem::workbench
