#include "workbench/preset/parameters.h"

#include "render/packing_view.h"
#include "workbench/system/formatting.h"
#include "workbench/preset/scenario.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

namespace rockdem::workbench {

namespace {

using Value = std::optional<double>;
using Get = Value (*)(const Scenario&);

constexpr double unbounded = std::numeric_limits<double>::infinity();

using Fallback = nlohmann::json;

// Each helper declares a field; `fallback` is what a preset leaving it out gets (null: none).
Parameter declared(std::string path, ParameterType type, Range range, std::string help, Fallback fallback = nullptr) {
    Parameter p;
    p.path = std::move(path);
    p.type = type;
    p.range = range;
    p.help = std::move(help);
    p.fallback = std::move(fallback);
    return p;
}
Parameter number(std::string path, Range range, std::string help, Get value, Fallback fallback = nullptr) {
    Parameter p = declared(std::move(path), ParameterType::number, range, std::move(help), std::move(fallback));
    p.value = value;
    return p;
}
Parameter integer(std::string path, double min, double max, std::string help, Get value, Fallback fallback = nullptr) {
    Parameter p = declared(std::move(path), ParameterType::integer, Range::between(min, max, ""), std::move(help), std::move(fallback));
    p.value = value;
    return p;
}
// A number every scenario holds, declared by one accessor of its field
// (`[](auto& s) -> auto& { return s.material.density; }`): the registry reads it through
// `value`, the preset reader stores it through `assign`.
template <auto field>
Parameter field_number(std::string path, Range range, std::string help) {
    Parameter p = number(std::move(path), range, std::move(help), [](const Scenario& s) -> Value { return field(s); });
    p.assign = [](Scenario& s, double v) { field(s) = v; };
    return p;
}
// A number of the material: a field_number with its symbol and how the law's scale moves it.
template <auto field>
Parameter material_number(std::string path, std::string symbol, LawScale scale, Range range, std::string help) {
    Parameter p = field_number<field>(std::move(path), range, std::move(help));
    p.symbol = std::move(symbol);
    p.scale = scale;
    return p;
}
Parameter boolean(std::string path, std::string help, bool (*truth)(const Scenario&), Fallback fallback = nullptr) {
    Parameter p = declared(std::move(path), ParameterType::boolean, {}, std::move(help), std::move(fallback));
    p.truth = truth;
    return p;
}
Parameter text(std::string path, std::string help, Fallback fallback = nullptr) {
    return declared(std::move(path), ParameterType::text, {}, std::move(help), std::move(fallback));
}
Parameter choice(std::string path, const std::vector<std::string>& choices, std::string help, std::string (*word)(const Scenario&),
                 Fallback fallback = nullptr) {
    Parameter p = declared(std::move(path), ParameterType::choice, {}, std::move(help), std::move(fallback));
    p.choices = choices;
    p.word = word;
    return p;
}
Parameter numbers(std::string path, Range range, std::string help) { return declared(std::move(path), ParameterType::numbers, range, std::move(help)); }

// Open at the bottom (> lo) or the top (< hi) where the model needs it.
Range above(double lo, double hi, const char* unit) { return {lo, hi, true, false, unit}; }
Range below(double lo, double hi, const char* unit) { return {lo, hi, false, true, unit}; }

// Physical ranges (presets/README.md, "Ranges"): wide enough for any rock and any laboratory,
// narrow enough that no product of them (forces σ ℓ t, masses ρ π R² t, stiffnesses E t, the
// time step) overflows or underflows a double. A strength of 1e12 Pa stands for "never breaks".
const Range stress_range = Range::between(0.0, 1e12, "Pa");
const Range length_range = Range::between(1e-7, 10.0, "m");

Value assembly_only(const Scenario& s, double v) { return s.specimen.is_assembly() ? Value(v) : std::nullopt; }
Value for_kinds(const Scenario& s, std::initializer_list<SpecimenKind> kinds, double v) {
    return std::find(kinds.begin(), kinds.end(), s.specimen.kind) != kinds.end() ? Value(v) : std::nullopt;
}
Value irregular_only(const Scenario& s, double v) { return for_kinds(s, {SpecimenKind::irregular}, v); }
Value excavation_only(const Scenario& s, double v) { return s.test.kind == TestKind::excavation ? Value(v) : std::nullopt; }
Value seeded_only(const Scenario& s, double v) { return for_kinds(s, {SpecimenKind::irregular, SpecimenKind::random, SpecimenKind::genesis}, v); }
Value genesis_only(const Scenario& s, double v) { return for_kinds(s, {SpecimenKind::genesis}, v); }

// A number of a law's table (law_number.h) at `path`: it has a value only in a scenario of
// `kind`, and `params` finds where the table's fields live in a scenario.
template <const auto& n, auto params, sim::LawKind kind>
Parameter law_number(std::string path, std::string help) {
    constexpr LawScale scales[] = {LawScale::kept, LawScale::modulus, LawScale::stress, LawScale::opening, LawScale::decay};
    Parameter p = declared(std::move(path), ParameterType::number, Range{n.min, n.max, n.min_open, n.max_open, n.unit}, std::move(help));
    p.value = [](const Scenario& s) -> Value {
        if (s.material.law != kind) return std::nullopt;
        auto fields = params(s);  // a copy: the table's fields are non-const references
        return n.field(fields);
    };
    p.assign = [](Scenario& s, double v) { n.field(params(s)) = v; };
    p.symbol = n.symbol;
    p.scale = scales[std::size_t(n.scale)];
    p.law = kind;
    return p;
}

// The paper's law (sim/law/contact_law.h): the element's number k of its table, and a branch's
// plastic function (b1 … b5, each help completed with the branch's H(α)).
constexpr auto paper_law = [](auto& s) -> auto& { return s.material.contact; };
template <std::size_t k>
Parameter paper_number() {
    static constexpr const auto& n = sim::paper_law_numbers[k];
    return law_number<n, paper_law, sim::LawKind::nardin>(std::string("material.") + n.key, n.help);
}
template <sim::PlasticFunction sim::ContactParams::*branch, std::size_t... k>
void add_plastic_function(std::vector<Parameter>& list, const std::string& block, const std::string& name, std::index_sequence<k...>) {
    const std::string of = " of " + name + "'s H(α) = b1 (α + b5)^b4 + b2 α + b3";
    constexpr auto branch_of = [](auto& s) -> auto& { return s.material.contact.*branch; };
    (list.push_back(law_number<sim::plastic_function_numbers[k].number, branch_of, sim::LawKind::nardin>(
         block + "." + sim::plastic_function_numbers[k].number.key,
         sim::plastic_function_numbers[k].number.help + of + sim::plastic_function_numbers[k].help_after)),
     ...);
}
template <sim::PlasticFunction sim::ContactParams::*branch>
void add_plastic_function(std::vector<Parameter>& list, const std::string& block, const std::string& name) {
    add_plastic_function<branch>(list, block, name, std::make_index_sequence<std::size(sim::plastic_function_numbers)>{});
}

// The parallel bond's numbers (sim/law/parallel_bond.h), at material.parallel_bond.<key>.
constexpr auto bond_law = [](auto& s) -> auto& { return s.material.parallel_bond; };
template <std::size_t... k>
void add_parallel_bond(std::vector<Parameter>& p, std::index_sequence<k...>) {
    (p.push_back(law_number<sim::parallel_bond_numbers[k], bond_law, sim::LawKind::parallel_bond>(
         std::string("material.parallel_bond.") + sim::parallel_bond_numbers[k].key, sim::parallel_bond_numbers[k].help)),
     ...);
}
void add_parallel_bond(std::vector<Parameter>& p) {
    add_parallel_bond(p, std::make_index_sequence<std::size(sim::parallel_bond_numbers)>{});
}

std::vector<Parameter> make_parameters() {
    std::vector<Parameter> p;
    p.push_back(text("name", "the preset's name: the output folder and the reports' titles"));
    p.push_back(text("description", "a sentence on what the preset shows", ""));
    p.push_back(text("source", "where its numbers come from", ""));

    p.push_back(text("material.rock", "the rock's name, for the reports"));
    p.push_back(choice("material.law", kind_names<sim::LawKind>(),
                      "the contact law: the paper's (its numbers at material.*) or Potyondy & Cundall's parallel bond (material.parallel_bond.*)",
                      [](const Scenario& s) { return kind_name(s.material.law); }, kind_name(sim::LawKind::nardin)));
    p.push_back(material_number<[](auto& s) -> auto& { return s.material.density; }>("material.density", "ρ", LawScale::kept,
                                                                                 Range::between(100.0, 30000.0, "kg/m³"), "the disks' density"));
    // The paper's law's table in the order of its preset block: E_n, E_t, each branch after its
    // strength, the shear limit's c and η and its pressure's reading, the cut-offs.
    p.push_back(paper_number<0>());
    p.push_back(paper_number<1>());
    p.push_back(paper_number<2>());
    add_plastic_function<&sim::ContactParams::tension>(p, "material.tension", "tension");
    p.push_back(paper_number<3>());
    add_plastic_function<&sim::ContactParams::compression>(p, "material.compression", "compression");
    add_plastic_function<&sim::ContactParams::shear>(p, "material.shear", "shear");
    p.push_back(paper_number<4>());
    p.push_back(paper_number<5>());
    p.push_back(choice("material.shear_pressure", shear_pressure_names(), "how ñ's pressure p is read from σ_n (model.md §3)",
                      [](const Scenario& s) { return shear_pressure_name(s.material.contact.shear_pressure); }, "compression_only"));
    p.back().symbol = "p read";
    p.back().law = sim::LawKind::nardin;
    p.push_back(paper_number<6>());
    p.push_back(paper_number<7>());
    add_parallel_bond(p);

    p.push_back(choice("specimen.kind", kind_names<SpecimenKind>(), "the micromodel (one contact element) or a packing",
                      [](const Scenario& s) { return kind_name(s.specimen.kind); }));
    p.push_back(number("specimen.radius", length_range, "R, the disks' (mean) radius",
                       [](const Scenario& s) -> Value { return s.specimen.radius; }, Specimen{}.radius));
    p.push_back(number("specimen.thickness", Range::between(1e-7, 100.0, "m"), "t, the out-of-plane thickness",
                       [](const Scenario& s) -> Value { return s.specimen.thickness; }, Specimen{}.thickness));
    p.push_back(integer("specimen.columns", 2, 2000, "packings: disks across",
                        [](const Scenario& s) { return assembly_only(s, s.specimen.columns); }, Specimen{}.columns));
    p.push_back(integer("specimen.rows", 3, 2000, "packings: rows of disks, the gripped end rows included",
                        [](const Scenario& s) { return assembly_only(s, s.specimen.rows); }, Specimen{}.rows));
    p.push_back(number("specimen.bond_tolerance", Range::between(0.0, 1.0, "× R̄"), "packings: pairs whose gap is below this × R̄ are bonded",
                       [](const Scenario& s) { return assembly_only(s, s.specimen.bond_tolerance); }, Specimen{}.bond_tolerance));
    p.push_back(choice("specimen.lattice", kind_names<sim::Lattice>(), "irregular: the regular packing it perturbs",
                      [](const Scenario& s) { return kind_name(s.specimen.lattice); }));
    p.push_back(integer("specimen.seed", 0, 9007199254740992.0, "irregular, random: the first configuration's seed",
                        [](const Scenario& s) { return seeded_only(s, double(s.specimen.perturbation.seed)); }, sim::Perturbation{}.seed));
    p.push_back(number("specimen.amplitude", Range::between(0.0, 1.0, "× R"), "irregular: the largest displacement of a perturbed disk",
                       [](const Scenario& s) { return irregular_only(s, s.specimen.perturbation.amplitude); }));
    p.push_back(boolean("specimen.keep_lattice_bonds", "irregular: also bond every pair of the unperturbed lattice, whatever its new gap",
                       [](const Scenario& s) { return s.specimen.keep_lattice_bonds; }, Specimen{}.keep_lattice_bonds));
    p.push_back(number("specimen.fraction", Range::between(0.0, 1.0, ""), "irregular: the fraction of free disks perturbed",
                       [](const Scenario& s) { return irregular_only(s, s.specimen.perturbation.fraction); }, sim::Perturbation{}.fraction));
    p.push_back(number("specimen.radius_scatter", Range::between(0.0, 0.5, "× R"), "irregular: radii scattered uniformly by up to this",
                       [](const Scenario& s) { return irregular_only(s, s.specimen.perturbation.radius_scatter); }, sim::Perturbation{}.radius_scatter));
    p.push_back(integer("specimen.configurations", 1, 100, "irregular, random: configurations run (seeds seed, seed + 1, …)",
                        [](const Scenario& s) { return seeded_only(s, s.specimen.configurations); }, Specimen{}.configurations));
    p.push_back(number("specimen.radius_spread", Range{0.0, 1.0, true, true, "× R"},
                       "random, genesis: radii uniform in R × [1 − spread, 1 + spread] (equal radii do not settle: take a lattice)",
                       [](const Scenario& s) { return for_kinds(s, {SpecimenKind::random, SpecimenKind::genesis}, s.specimen.radius_spread); }, Specimen{}.radius_spread));
    p.push_back(number("specimen.initial_porosity", Range{0.0, 0.5, true, false, ""},
                       "genesis: n_0, the porosity at which the vessel is filled at full size (P&C: 0.08 in 2D, overlapped)",
                       [](const Scenario& s) { return genesis_only(s, s.specimen.initial_porosity); }, Specimen{}.initial_porosity));
    p.push_back(number("specimen.isotropic_stress", Range{0.0, 1e9, true, true, "Pa"}, "genesis: σ_0, the isotropic stress installed in the vessel before bonding",
                       [](const Scenario& s) { return genesis_only(s, s.specimen.isotropic_stress); }, Specimen{}.isotropic_stress));
    p.push_back(integer("specimen.floater_contacts", 0, 6, "genesis: n_f, floaters (disks with fewer contacts) are grown to touch this many",
                        [](const Scenario& s) { return genesis_only(s, double(s.specimen.floater_contacts)); }, Specimen{}.floater_contacts));
    p.push_back(declared("specimen.region", ParameterType::shape, {},
                         "packings: any shape (polygon with holes, circle, rectangle, SVG path, PNG mask): the packing cut to the disks it holds wholly"));
    p.push_back(declared("specimen.cracks", ParameterType::polylines, {}, "packings: notches and pre-existing cracks, polylines no bond crosses"));
    p.push_back(declared("specimen.groups", ParameterType::shape, {}, "packings: named groups of disks, {NAME: a polygon, circle or rectangle their centres lie in}"));
    p.push_back(integer("specimen.release_max_steps", 1, 1e9,
                        "genesis, parallel bond: the release from the vessel ends after this many explicit steps, settled or not (the run warns of an unsettled one)",
                        [](const Scenario& s) { return genesis_only(s, double(s.specimen.release_max_steps)); }, Specimen{}.release_max_steps));

    p.push_back(choice("test.kind", kind_names<TestKind>(), "the laboratory test (packings: traction, compression, biaxial or brazilian)",
                      [](const Scenario& s) { return kind_name(s.test.kind); }));
    p.push_back(number("test.strain_rate", Range::between(1e-12, 1e4, "1/s"), "the imposed strain rate; packings must give it, the micromodel's (its pseudo-time) defaults to " + format_number(Test{}.strain_rate),
                       [](const Scenario& s) -> Value { return s.test.strain_rate; }));
    p.push_back(number("test.max_strain", above(0.0, 1.0, ""), "the strain magnitude at which the test ends",
                       [](const Scenario& s) -> Value { return s.specimen.is_assembly() ? s.test.uniaxial.max_strain : s.test.protocol.max_strain; }));
    p.push_back(number("test.stop_fraction", below(0.0, 1.0, ""), "end once past the peak and |σ| < this × peak (0: never); default 0.02 for packings, 0 for the micromodel",
                       [](const Scenario& s) -> Value { return s.specimen.is_assembly() ? s.test.uniaxial.stop_fraction : s.test.protocol.stop_fraction; }));
    p.push_back(integer("test.stop_hold_steps", 1, 1e9, "packings: … for this many consecutive steps",
                        [](const Scenario& s) { return assembly_only(s, double(s.test.uniaxial.stop_hold_steps)); }, sim::UniaxialProtocol{}.stop_hold_steps));
    p.push_back(integer("test.max_steps", 1, 1e12, "packings: steps at most",
                        [](const Scenario& s) { return assembly_only(s, double(s.test.uniaxial.max_steps)); }, sim::UniaxialProtocol{}.max_steps));
    p.push_back(boolean("test.affine_start", "packings: start from the imposed strain rate's affine velocity field",
                       [](const Scenario& s) { return s.test.uniaxial.affine_start; }, sim::UniaxialProtocol{}.affine_start));
    p.push_back(integer("test.ramp_steps", 0, 1e9, "packings without affine_start: steps over which the grips' velocity ramps up",
                        [](const Scenario& s) { return assembly_only(s, double(s.test.uniaxial.ramp_steps)); }, sim::UniaxialProtocol{}.ramp_steps));
    p.push_back(choice("test.loading", kind_names<Loading>(), "packings: gripped end rows, or rigid frictional platens (compression, biaxial)",
                      [](const Scenario& s) { return kind_name(s.test.loading); }));
    p.push_back(numbers("test.confining", stress_range, "biaxial: the confining stress σ3 on the sides; a list runs the family and fits its envelope"));
    p.push_back(number("test.diameter", Range::between(0.0, 100.0, "m"), "brazilian: the disc's diameter D, ≥ 20 R (default: the largest the packing's footprint holds)",
                       [](const Scenario& s) -> Value {
                           if (s.test.kind != TestKind::brazilian || s.test.diameter <= 0.0) return std::nullopt;
                           return s.test.diameter;
                       }));
    p.push_back(number("test.confinement_tolerance", Range::between(1e-9, 1.0, ""),
                       "biaxial: axial loading starts once the unbalanced-force ratio under σ3 is below this",
                       [](const Scenario& s) -> Value {
                           if (s.test.kind != TestKind::biaxial) return std::nullopt;
                           return s.test.uniaxial.confinement_tolerance;
                       }, sim::UniaxialProtocol{}.confinement_tolerance));
    p.push_back(number("test.platen_friction", Range::between(0.0, 10.0, ""), "platens: Coulomb coefficient disk–platen (default material.friction)",
                       [](const Scenario& s) { return assembly_only(s, s.test.platen_friction); }));
    p.push_back(choice("test.lateral", kind_names<Lateral>(), "packings: grips free to move sideways (lubricated) or fixed",
                      [](const Scenario& s) { return kind_name(s.test.lateral); }, kind_name(Test{}.lateral)));
    p.push_back(choice("test.post_peak", kind_names<PostPeak>(), "packings: the post-peak branch (homogeneous needs the implicit solver)",
                      [](const Scenario& s) { return kind_name(s.test.post_peak); }, kind_name(Test{}.post_peak)));
    p.push_back(number("test.strain_increment", above(0.0, 1e-2, ""), "micromodel: the strain step",
                       [](const Scenario& s) -> Value { return s.specimen.is_assembly() ? std::nullopt : Value(s.test.protocol.strain_increment); }));
    p.push_back(numbers("test.unload_at_strains", {0.0, 1.0, true, true, ""}, "cyclic_traction: increasing strains at which to unload, below max_strain"));
    p.push_back(numbers("test.normal_stresses", stress_range, "shear: the normal stresses p of the family, below the compression strength"));

    p.push_back(number("test.in_situ_stress.xx", Range::any("Pa"), "excavation: the in-situ stress σxx installed (compression positive)",
                       [](const Scenario& s) -> Value { return excavation_only(s, -s.test.excavation.in_situ.xx); }));
    p.push_back(number("test.in_situ_stress.yy", Range::any("Pa"), "excavation: the in-situ stress σyy installed (compression positive)",
                       [](const Scenario& s) -> Value { return excavation_only(s, -s.test.excavation.in_situ.yy); }));
    p.push_back(number("test.in_situ_stress.xy", Range::any("Pa"), "excavation: the in-situ shear stress σxy installed (compression positive)",
                       [](const Scenario& s) -> Value { return excavation_only(s, -s.test.excavation.in_situ.xy); }, 0.0));
    p.push_back(integer("test.installation_stages", 1, 1e6, "excavation: equal steps in which the in-situ stress is raised, each to equilibrium",
                        [](const Scenario& s) { return excavation_only(s, double(s.test.excavation.installation_stages)); },
                        sim::ExcavationProtocol{}.installation_stages));
    p.push_back(declared("test.excavation", ParameterType::shape, {}, "excavation: the disks whose centres lie in this polygon, circle or rectangle are removed"));
    p.push_back(integer("test.stages", 1, 1e6, "excavation: stages in which the removed disks' support is relaxed, each to equilibrium",
                        [](const Scenario& s) { return excavation_only(s, double(s.test.excavation.stages)); }, sim::ExcavationProtocol{}.stages));
    p.push_back(number("test.tolerance", Range::between(1e-12, 1.0, ""), "excavation: a stage ends once the unbalanced-force ratio is below this (explicit solver)",
                       [](const Scenario& s) { return excavation_only(s, s.test.excavation.tolerance); }, sim::ExcavationProtocol{}.tolerance));
    p.push_back(declared("test.families", ParameterType::families, {}, "sensitivity families (micromodel, paper §3): members that set material or specimen numbers"));

    p.push_back(choice("solver.kind", kind_names<SolverKind>(), "packings: explicit DEM or the implicit quasi-static solver",
                      [](const Scenario& s) { return kind_name(s.solver.kind); }));
    p.push_back(integer("solver.threads", 1, 256, "threads of a run's parallel loops, at most (results do not depend on them)",
                        [](const Scenario& s) { return assembly_only(s, s.solver.threads()); }, sim::ExplicitSettings{}.threads));
    p.push_back(number("solver.local_damping", below(0.0, 1.0, ""), "explicit: Cundall's local damping coefficient",
                       [](const Scenario& s) { return assembly_only(s, s.solver.explicit_settings.local_damping); }, sim::ExplicitSettings{}.local_damping));
    p.push_back(number("solver.viscous_damping", Range::between(0.0, 1.0, "of critical"), "explicit: contact dashpots",
                       [](const Scenario& s) { return assembly_only(s, s.solver.explicit_settings.viscous_damping); }, sim::ExplicitSettings{}.viscous_damping));
    p.push_back(number("solver.safety", above(0.0, 1.0, "of the critical time step"), "explicit: the time step",
                       [](const Scenario& s) { return assembly_only(s, s.solver.explicit_settings.safety); }, sim::ExplicitSettings{}.safety));
    p.push_back(number("solver.density_scaling", Range::between(1.0, 1e12, ""), "explicit: mass and inertia × this",
                       [](const Scenario& s) { return assembly_only(s, s.solver.explicit_settings.density_scaling); }, sim::ExplicitSettings{}.density_scaling));
    p.push_back(number("solver.initial_step", above(0.0, 1.0, "strain"), "implicit: the first load step, ≤ test.max_strain (default max_strain / 300)",
                       [](const Scenario& s) { return assembly_only(s, s.solver.implicit_settings.initial_step); }));
    p.push_back(number("solver.max_step", Range::between(0.0, 1.0, "strain"), "implicit: the largest load step, in [initial_step, max_strain]",
                       [](const Scenario& s) { return assembly_only(s, s.solver.implicit_settings.max_step); }));
    p.push_back(number("solver.min_step", above(0.0, 1.0, "strain"), "implicit: the smallest load step, ≤ initial_step",
                       [](const Scenario& s) { return assembly_only(s, s.solver.implicit_settings.min_step); }));
    p.push_back(number("solver.opening_step", above(0.0, 10.0, "× the contact's elastic-limit opening"), "implicit: a step of opening control",
                       [](const Scenario& s) { return assembly_only(s, s.solver.implicit_settings.opening_step); }, sim::ImplicitSettings{}.opening_step));
    p.push_back(number("solver.force_tolerance", above(0.0, 0.1, "of the contact forces' norm"), "implicit: Newton's residual tolerance",
                       [](const Scenario& s) { return assembly_only(s, s.solver.implicit_settings.force_tolerance); }, sim::ImplicitSettings{}.force_tolerance));
    p.push_back(number("solver.energy_tolerance", above(0.0, 0.1, "of the first iteration's work"), "implicit: Newton's work tolerance",
                       [](const Scenario& s) { return assembly_only(s, s.solver.implicit_settings.energy_tolerance); }, sim::ImplicitSettings{}.energy_tolerance));
    p.push_back(integer("solver.max_iterations", 1, 1000, "implicit: Newton iterations of a step at most",
                        [](const Scenario& s) { return assembly_only(s, s.solver.implicit_settings.max_iterations); }, sim::ImplicitSettings{}.max_iterations));
    p.push_back(boolean("solver.line_search", "implicit: Newton with a line search",
                        [](const Scenario& s) { return s.solver.implicit_settings.line_search; }, sim::ImplicitSettings{}.line_search));
    p.push_back(number("solver.relaxation_tolerance", above(0.0, 1.0, "unbalanced-force ratio"), "implicit: a relaxation jump before the peak settles to this",
                       [](const Scenario& s) { return assembly_only(s, s.solver.implicit_settings.relaxation_tolerance); }, sim::ImplicitSettings{}.relaxation_tolerance));
    p.push_back(number("solver.post_peak_relaxation_tolerance", above(0.0, 1.0, "unbalanced-force ratio"),
                       "implicit: a relaxation jump past the peak (the grip force below 90 % of its largest) settles to this",
                       [](const Scenario& s) { return assembly_only(s, s.solver.implicit_settings.post_peak_relaxation_tolerance); }, sim::ImplicitSettings{}.post_peak_relaxation_tolerance));
    p.push_back(number("solver.min_jump_fraction", above(0.0, 1.0, "of max_step"),
                       "implicit: a relaxation jump from the peak that drops the force is redone with half the grip travel while it drops, down to this (1: never)",
                       [](const Scenario& s) { return assembly_only(s, s.solver.implicit_settings.min_jump_fraction); }, sim::ImplicitSettings{}.min_jump_fraction));
    p.push_back(integer("solver.relaxation_max_steps", 1, 1e9,
                        "implicit: a relaxation jump ends after this many explicit steps, balanced or not (the run warns of those it cut)",
                        [](const Scenario& s) { return assembly_only(s, double(s.solver.implicit_settings.relaxation_max_steps)); }, sim::ImplicitSettings{}.relaxation_max_steps));
    p.push_back(integer("solver.multigrid_unknowns", 1, 1e12,
                        "implicit: from this many unknowns (3 per disk) on, hardening displacement steps solve by multigrid and GMRES, not sparse LU",
                        [](const Scenario& s) { return assembly_only(s, double(s.solver.implicit_settings.multigrid_unknowns)); }, sim::ImplicitSettings{}.multigrid_unknowns));
    p.push_back(boolean("solver.compare", "also run the other solver on configuration 0 and compare",
                       [](const Scenario& s) { return s.solver.compare; }, Solver{}.compare));

    p.push_back(integer("output.record_every", 1, 1e9, "keep every n-th step in curve.csv (always the peak and the last)",
                        [](const Scenario& s) -> Value { return double(s.output.record_every); }, Output{}.record_every));
    p.push_back(integer("output.frames", 0, 1e9, "a frame every n steps (0: none), a multiple of record_every",
                        [](const Scenario& s) -> Value { return double(s.output.frames); }, Output{}.frames));
    p.push_back(number("output.magnification", Range::between(1.0, 1e6, ""), "frames draw displacements × this",
                       [](const Scenario& s) -> Value { return s.output.magnification; }, Output{}.magnification));
    p.push_back(choice("output.field", render::field_keys(), "the disks' colour in frames", [](const Scenario& s) { return s.output.field; }, Output{}.field));
    p.push_back(integer("output.frame_width", 320, 7680, "pixels of frames, key frames and plots",
                        [](const Scenario& s) -> Value { return s.output.frame_width; }, Output{}.frame_width));
    p.push_back(integer("output.frame_height", 240, 4320, "pixels of frames, key frames and plots",
                        [](const Scenario& s) -> Value { return s.output.frame_height; }, Output{}.frame_height));
    p.push_back(text("output.laboratory_curve", "a CSV (strain,stress_pa; tension positive) drawn over the curve plots", ""));
    p.push_back(boolean("output.post_peak_branches", "square packings: also the other post-peak branch and the micromodel",
                       [](const Scenario& s) { return s.output.post_peak_branches; }, Output{}.post_peak_branches));
    p.push_back(boolean("output.vtk", "packings: VTK frames (disks as points, contacts as lines) and run.pvd for ParaView",
                       [](const Scenario& s) { return s.output.vtk; }, Output{}.vtk));

    p.push_back(text("targets.source", "where the laboratory values come from", ""));
    for (const std::string& key : target_keys())
        p.push_back(declared("targets." + key, ParameterType::number, Range::any(""), "the laboratory value of result.json's " + key));
    return p;
}

std::string quoted_list(const std::vector<std::string>& words) {
    std::string list;
    for (const std::string& w : words) list += (list.empty() ? "\"" : ", \"") + w + "\"";
    return list;
}

}  // namespace

std::string Parameter::expected() const {
    switch (type) {
    case ParameterType::number: return range.describe();
    case ParameterType::integer:
        return "an integer in [" + format_number(range.min, "%.0f") + ", " + format_number(range.max, "%.0f") + "]";
    case ParameterType::boolean: return "true or false";
    case ParameterType::choice: return "one of " + quoted_list(choices);
    case ParameterType::text: return "a string";
    case ParameterType::numbers: return "an array of " + range.describe();
    case ParameterType::families: return "an array of {\"name\": …, \"members\": [{\"label\": …, \"set\": {PATH: number}}]}";
    case ParameterType::shape: return "an object naming one shape: polygon (with holes), circle, rectangle, svg or mask";
    case ParameterType::polylines: return "an array of polylines [[[x, y], …], …]";
    }
    return "";
}

const std::vector<Parameter>& parameters() {
    static const std::vector<Parameter> list = make_parameters();
    return list;
}

const Parameter* find_parameter(const std::string& path) {
    // The reader looks up every field of every preset it reads (a calibration reads thousands).
    static const std::map<std::string, const Parameter*> by_path = [] {
        std::map<std::string, const Parameter*> index;
        for (const Parameter& p : parameters()) index[p.path] = &p;
        return index;
    }();
    const auto it = by_path.find(path);
    return it == by_path.end() ? nullptr : it->second;
}

const Parameter& parameter(const std::string& path, const std::string& origin) {
    if (const Parameter* p = find_parameter(path)) return *p;
    std::vector<std::string> known;
    for (const Parameter& p : parameters()) known.push_back(p.path);
    const std::string near = nearest_name(path, known);
    throw PresetError(origin, path, "unknown parameter" + (near.empty() ? std::string() : " (did you mean \"" + near + "\"?)") +
                                        "; `rockdem parameters` lists them");
}

std::string shown_number(const Parameter& p, double value) {
    const std::string unit = p.range.unit;
    const auto shown = [&](double v, const std::string& in) { return p.symbol + " " + format_number(v, "%.4g") + (in.empty() ? "" : " " + in); };
    if (unit == "Pa" && p.scale == LawScale::modulus) return shown(value / 1e9, "GPa");
    if (unit == "Pa") return shown(value / 1e6, "MPa");
    if (unit == "m") return shown(value * 1e3, "mm");
    return shown(value, unit);
}

std::vector<ShownBlock> shown_law(const Scenario& s) {
    std::vector<ShownBlock> blocks;
    for (const Parameter& p : parameters()) {
        if (p.symbol.empty() || (p.law && *p.law != s.material.law)) continue;  // not the law's, or the other law's
        const std::string block = p.path.substr(0, p.path.rfind('.'));
        auto at = std::find_if(blocks.begin(), blocks.end(), [&](const ShownBlock& b) { return b.block == block; });
        if (at == blocks.end()) at = blocks.insert(blocks.end(), {block, {}});
        at->values.push_back(p.word ? p.symbol + " " + p.word(s) : shown_number(p, *p.value(s)));
    }
    return blocks;
}

Assignment parse_assignment(const std::string& text, const std::string& flag) {
    const std::size_t eq = text.find('=');
    if (eq == std::string::npos || eq == 0)
        throw PresetError(flag + " " + text, "", "expected PATH=VALUE, e.g. material.normal_modulus=4.9e9");
    Assignment a{text.substr(0, eq), nullptr, flag + " " + text};
    const std::string value = text.substr(eq + 1);
    const Parameter* p = find_parameter(a.path);
    // A value that is not JSON (a bare word) is a string; so is any value of a text field.
    nlohmann::json parsed = nlohmann::json::parse(value, nullptr, false);
    if (parsed.is_discarded() || (p && p->type == ParameterType::text && !parsed.is_string())) parsed = value;
    a.value = std::move(parsed);
    return a;
}

std::vector<Assignment> parse_assignments(const std::vector<std::string>& texts, const std::string& flag) {
    std::vector<Assignment> out;
    for (const std::string& t : texts) out.push_back(parse_assignment(t, flag));
    return out;
}

void check_assignment(const Assignment& a) {
    const Parameter& p = parameter(a.path, a.origin);
    const auto refuse = [&](const std::string& found) { throw PresetError(a.origin, a.path, "expected " + p.expected() + ", found " + found); };
    const nlohmann::json& v = a.value;
    switch (p.type) {
    case ParameterType::number:
        if (!v.is_number()) refuse(describe_json(v));
        if (!std::isfinite(v.get<double>())) refuse("a non-finite number");
        if (!p.range.contains(v.get<double>())) refuse(format_number(v.get<double>(), "%.6g"));
        return;
    case ParameterType::integer:
        if (!v.is_number_integer()) refuse(describe_json(v));
        if (!p.range.contains(v.get<double>())) refuse(v.dump());
        return;
    case ParameterType::boolean:
        if (!v.is_boolean()) refuse(describe_json(v));
        return;
    case ParameterType::choice: {
        if (!v.is_string()) refuse(describe_json(v));
        const std::string word = v.get<std::string>();
        if (std::find(p.choices.begin(), p.choices.end(), word) != p.choices.end()) return;
        const std::string near = nearest_name(word, p.choices);
        refuse("\"" + word + "\"" + (near.empty() ? "" : " (did you mean \"" + near + "\"?)"));
        return;
    }
    case ParameterType::text:
        if (!v.is_string()) refuse(describe_json(v));
        return;
    case ParameterType::numbers:
        if (v.is_number() && std::isfinite(v.get<double>()) && p.range.contains(v.get<double>())) return;  // a list of one
        if (!v.is_array()) refuse(describe_json(v));
        for (const nlohmann::json& x : v)
            if (!x.is_number() || !std::isfinite(x.get<double>()) || !p.range.contains(x.get<double>())) refuse(v.dump());
        return;
    case ParameterType::families:
    case ParameterType::polylines:
        if (!v.is_array()) refuse(describe_json(v));
        return;
    case ParameterType::shape:
        if (!v.is_object()) refuse(describe_json(v));
        return;
    }
}

}  // namespace rockdem::workbench
