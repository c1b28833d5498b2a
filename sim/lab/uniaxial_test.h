// Uniaxial traction and compression of an assembly between grips, under displacement
// control, with the macro measures of model.md §5 recorded as the run goes.
#pragma once

#include "sim/model/assembly.h"
#include "sim/solvers/explicit/explicit_solver.h"
#include "sim/solvers/implicit/implicit_solver.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace rockdem::sim {

struct UniaxialProtocol {
    bool tension = true;
    double strain_rate = 1.0;          // 1/s, of the grip separation over H
    double max_strain = 0.01;          // magnitude at which the test ends
    double stop_fraction = 0.05;       // end once past the peak and |σ| < this × peak (0: never) …
    std::int64_t stop_hold_steps = 200;  // … for this many consecutive steps (not a passing transient)
    // Start from the affine velocity field of the imposed strain rate (v ∝ height), so the
    // specimen is in its quasi-static steady state from the first step; otherwise the grip
    // velocity ramps up linearly over ramp_steps.
    bool affine_start = true;
    std::int64_t ramp_steps = 200;
    std::int64_t record_every = 20;    // a curve row every n steps (and at every break)
    std::int64_t max_steps = 20'000'000;
    // Biaxial compression (platens, explicit solver), with confining > 0: both sides held at σ3
    // (Pa, compression positive) by forces on the side disks — a flexible boundary, like a
    // laboratory membrane, exact as a boundary condition. First the confinement: σ3 ramps up on
    // the sides and, through a servo on the top platen, axially, at the test's strain rate;
    // then it is held until the unbalanced-force ratio is below confinement_tolerance; then
    // the axial loading, whose strain and deviatoric stress start there.
    double confining = 0.0;
    double confinement_tolerance = 1e-3;
};

// One recorded state (SI, tension positive).
struct MacroRow {
    std::int64_t step = 0;
    double time = 0.0;               // s
    double strain = 0.0;             // δ/H
    double stress = 0.0;             // Pa, mean of the two grips' reactions over L t
    double lateral_strain = 0.0;     // change of the mean distance between the side disks
    double kinetic_ratio = 0.0;      // kinetic energy / strain energy in the contacts
    double unbalanced_ratio = 0.0;   // mean unbalanced force / mean contact force
    PathControl control = PathControl::dynamic;  // how the step was solved
    std::int32_t iterations = 0;     // Newton iterations of an implicit load step
    std::int64_t unstable = 0;       // contacts whose law snapped (E + H' < 0) in this step
    std::int64_t yielded = 0, softened = 0, broken_tension = 0, broken_shear = 0, reclosed = 0;  // cumulative
    double confining = 0.0;          // Pa, biaxial: σ3 the specimen's sides actually carry (compression positive)
};

// One contact's break (crack statistics: by mode, where, when).
struct Crack {
    std::int32_t contact = -1;
    std::int64_t step = 0;
    double strain = 0.0;             // the test's strain when it broke
    double x = 0.0, y = 0.0;         // the contact's point at creation, m
    bool tension = true;             // broken in tension (else in shear)
};

// The confinement phase of a biaxial test, from the start to the start of axial loading.
struct Confinement {
    std::int64_t steps = 0;
    double axial_strain = 0.0;       // platen gap change / H (tension positive)
    double lateral_strain = 0.0;     // change of the side disks' mean distance / its start
    double axial_stress = 0.0;       // Pa, the platens' mean compression at its end
    double unbalanced_ratio = 0.0;   // at its end
    bool settled = false;            // the ratio fell below the tolerance (else it ended at its step limit)
};

struct FirstCrack {
    std::int64_t step = -1;
    std::int32_t contact = -1;
    double x = 0.0, y = 0.0;         // contact point at creation, m
    double strain = 0.0;
    bool tension = true;             // broken in tension (else in shear)
};

struct UniaxialResult {
    std::vector<MacroRow> rows;
    MacroRow peak;                   // the step of largest |σ| (every step is checked)
    FirstCrack first_crack;
    std::int64_t steps = 0;
    double time_step = 0.0;          // s (explicit)
    std::int64_t newton_iterations = 0, factorizations = 0, evaluations = 0, relaxation_steps = 0;  // implicit
    std::int64_t capped_relaxations = 0;  // implicit: relaxation jumps stopped by their step limit, not balanced
    std::int64_t multigrid_builds = 0;  // implicit: Jacobians given a multigrid hierarchy instead of an LU
    std::string stopped_because;     // "max_strain", "post-peak stress below stop_fraction", no_progress, …
    std::int32_t non_finite_disk = -1;
    Confinement confinement;         // biaxial tests
    std::vector<Crack> cracks;       // every break, by step and then contact index
};

// An implicit test that leaves the strain where it was for this many load steps in a row
// stops, with this as its reason: a path the controller cannot follow on, not a run to spin.
inline constexpr std::int64_t no_progress_steps = 1000;
inline constexpr const char* no_progress = "no progress: 1000 load steps in a row left the strain where it was";

struct SpecimenFrame {
    double width = 0.0;   // L, m
    double height = 0.0;  // H, m
};

// Which solver advances the test: the explicit one (a step is a time step) or the implicit
// one (a step is a load step, every one recorded, time_s the pseudo-time of the strain path).
struct SolverChoice {
    SolverChoice(const ExplicitSettings& settings) : explicit_settings(settings) {}
    SolverChoice(const ImplicitSettings& settings) : implicit(true), implicit_settings(settings) {}
    bool implicit = false;
    ExplicitSettings explicit_settings;
    ImplicitSettings implicit_settings;
};

using RecordCallback = std::function<void(const MacroRow&, const Assembly&)>;

// What the test itself carries from step to step.
struct TestState {
    MacroRow running;               // cumulative counts and the light measures of every step
    // Where strain and lateral strain count from: the platens (or grips) and the side disks'
    // mean distance at the start of axial loading.
    double top_start = 0.0, bottom_start = 0.0, width_start = 0.0;
    bool confining = false;         // biaxial: still in the confinement phase
    std::int64_t below_since = -1;  // first step of the current run below stop_fraction past the peak
    double path_length = 0.0;       // implicit: Σ |Δε| of the load steps
    std::int64_t still_since = -1;  // implicit: first load step of the current run that left the strain where it was
    UniaxialResult result;          // rows so far
};

// A run's whole state between two steps: the assembly's state (its model is the specimen's,
// rebuilt and checked by fingerprint on resume), its solver's state and the test's.
// A test built from it continues bit for bit as the run it was taken from would have
// (run_state.h writes and reads it).
struct RunState {
    std::uint64_t model = 0;  // model_fingerprint of the assembly it was taken from
    AssemblyState assembly;
    bool implicit = false;
    ExplicitState explicit_state;  // when !implicit
    ImplicitState implicit_state;  // when implicit
    TestState test;
};

// The test step by step (the interactive session advances it command by command).
class UniaxialTest {
public:
    // Steps `assembly.state` (its model is read only). With `resumed` (taken by checkpoint() of
    // a test of the same assembly, parameters, solver, protocol and frame), the assembly's,
    // the solver's and the test's states become its and the test goes on from there; a state
    // of another model (fingerprint) is refused.
    UniaxialTest(Assembly& assembly, const ContactChoice& law, const SolverChoice& solver,
                 const UniaxialProtocol& protocol, const SpecimenFrame& frame, RecordCallback on_record = {},
                 const RunState* resumed = nullptr);
    ~UniaxialTest();

    bool step();                                   // one step; false once the test has stopped
    // Custom loading (explicit solver): the grips move at `factor` × the protocol's rate from the
    // next step (−1 unloads, 0 holds). Not part of a checkpoint. The implicit solver refuses it.
    void set_grip_speed_factor(double factor);
    bool stopped() const { return !s_.result.stopped_because.empty(); }
    const MacroRow& current() const { return s_.running; }
    const UniaxialResult& so_far() const { return s_.result; }  // rows recorded so far
    RunState checkpoint() const;                   // between steps: everything to go on from here
    // Stops the test here ("interrupted"), the current step recorded: finish() then gives
    // what the run has so far.
    void interrupt();
    UniaxialResult finish();                       // the result, the peak among its rows

private:
    void measure(MacroRow& row) const;
    void add_cracks(std::int64_t step);  // the contacts that broke in this step
    void record(MacroRow row);
    // Every disk's vy from the loading's affine field (from `bottom`, over `height`), as the loading starts.
    void start_affine_motion(const std::vector<double>& y, double bottom, double height);
    void confinement_step(std::int64_t step, StepReport& report);
    void start_axial_loading(std::int64_t step, double unbalanced, bool settled);
    double side_width() const;                  // m, between the side disks' mean x
    double gap_ratio() const;                   // platen gap / its start
    double platen_stress() const;               // Pa, the platens' mean reaction over L t (tension positive)
    void set_confining_forces(double sigma);    // σ × t × tributary height × gap ratio, inwards
    double confining_stress_held() const;       // Pa, what the sides' contacts push back with
    std::int64_t confinement_ramp_steps() const;
    double confining_target(std::int64_t step) const;  // Pa, σ3 as the confinement ramps it up

    const Assembly& specimen_;  // what the observers see
    const Model& model_;
    AssemblyState& state_;
    const ContactChoice law_;
    const ContactParams& params_ = law_.nardin;
    ExplicitState explicit_state_;  // the solver's, stepped in place
    ImplicitState implicit_state_;
    std::unique_ptr<ExplicitSolver> explicit_;
    std::unique_ptr<ImplicitSolver> implicit_;
    const UniaxialProtocol protocol_;
    const SpecimenFrame frame_;
    RecordCallback on_record_;
    std::vector<std::int32_t> top_, bottom_, left_, right_;  // grips and the side disks

    double full_speed_ = 0.0;
    double speed_factor_ = 1.0;
    bool platens_ = false;
    std::vector<double> tributary_;   // per side disk (left_ then right_): its share of the initial platen gap, m
    std::vector<double> confining_fx_;  // per disk, N: the confining forces (empty unless biaxial)
    double servo_time_ = 0.0;           // s, the top platen servo's time constant in the confinement
    std::vector<std::uint8_t> cracked_;  // per contact: already in the result's cracks
    TestState s_;
};

// Runs the test on `assembly` (changed in place). `on_record` sees every recorded row.
UniaxialResult run_uniaxial(Assembly& assembly, const ContactChoice& law, const SolverChoice& solver,
                            const UniaxialProtocol& protocol, const SpecimenFrame& frame, const RecordCallback& on_record = {});

}  // namespace rockdem::sim
