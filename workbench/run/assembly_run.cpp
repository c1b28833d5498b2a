#include "workbench/run/assembly_run.h"

#include "workbench/run/checkpoint.h"
#include "workbench/run/post_peak.h"
#include "workbench/system/interrupt.h"
#include "workbench/system/formatting.h"
#include "workbench/system/version.h"
#include "workbench/preset/scenario_reader.h"

#include <cmath>
#include <chrono>
#include <stdexcept>

namespace rockdem::workbench {

namespace {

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
        if (c->state.model != sim::model_fingerprint(built.model))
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

constexpr double min_steps_to_the_end = 100;

// A test that cannot reach test.max_strain within test.max_steps is refused before the first
// step, and one that would reach it in a few steps too. At test.strain_rate = 1e-12 an explicit
// run stepped 26 minutes at strain 0 and stopped on max_steps without a word (issue 42). The
// explicit solver needs max_strain / (rate × time step) steps; the implicit one at least
// max_strain / solver.max_step load steps.
void check_steps_reach_the_end(const Scenario& scenario, double time_step) {
    const sim::UniaxialProtocol& p = scenario.test.uniaxial;
    const std::string reach = " to reach test.max_strain " + format_number(p.max_strain, "%.6g") + ", more than test.max_steps " + std::to_string(p.max_steps);
    if (time_step <= 0.0) {  // the implicit solver
        const double largest = scenario.solver.implicit_settings.max_step;
        const double needed = std::ceil(p.max_strain / largest);
        if (needed <= double(p.max_steps)) return;
        throw PresetError(scenario.file, "solver.max_step",
                          "load steps of at most " + format_number(largest, "%.3g") + " need at least " + format_number(needed, "%.3g") + " of them" +
                              reach + ": expected a solver.max_step of " + format_number(p.max_strain / double(p.max_steps), "%.3g") +
                              " at least, or a larger test.max_steps");
    }
    const double to_the_end = p.max_strain / (p.strain_rate * time_step);
    if (to_the_end < min_steps_to_the_end)  // a density scaling of 3e8 once ran a whole traction test in one step, without a word
        throw PresetError(scenario.file, "test.strain_rate",
                          format_number(p.strain_rate, "%.6g") + " /s at a time step of " + format_number(time_step, "%.3g") + " s reaches test.max_strain " +
                              format_number(p.max_strain, "%.6g") + " in " + format_number(to_the_end, "%.3g") + " steps, fewer than " +
                              format_number(min_steps_to_the_end, "%g") + ": no quasi-static test; expected a rate of " +
                              format_number(p.max_strain / (min_steps_to_the_end * time_step), "%.3g") +
                              " /s at most (a smaller solver.density_scaling shortens the time step)");
    const double needed = to_the_end + double(p.ramp_steps);
    if (needed <= double(p.max_steps)) return;
    const double slowest = p.max_strain / (double(p.max_steps - p.ramp_steps) * time_step);
    throw PresetError(scenario.file, "test.strain_rate",
                      format_number(p.strain_rate, "%.6g") + " /s at a time step of " + format_number(time_step, "%.3g") + " s needs about " +
                          format_number(needed, "%.3g") + " steps" + reach + ": expected a rate of " + format_number(slowest, "%.3g") +
                          " /s at least, or a larger test.max_steps");
}

AssemblyCurve run_configuration(const Scenario& scenario, int index, const RunObserver& observer, const sim::SolverChoice& solver,
                                Checkpointing* checkpointing = nullptr) {
    BuiltSpecimen built = build_specimen(scenario, index);
    AssemblyCurve curve;
    curve.porosity = built.porosity;
    curve.disks = built.assembly.size();
    curve.coordination = sim::coordination_number(built.assembly.state);
    curve.bonds = built.bonds;
    curve.disc_diameter = built.disc_diameter;
    curve.genesis = built.genesis;
    curve.extent = sim::initial_extent(built.assembly.model.disks);
    curve.band_bonds = bonds_by_band(built.assembly, curve.extent);
    const sim::RunState* resumed = checkpointing ? checkpointing->resumed(index, built.assembly) : nullptr;
    if (resumed && observer.restore) observer.restore(checkpointing->observer_state());
    // The rows the test records as it starts wait for the check of its rate: a refused run draws no frame.
    bool checked = false;
    std::vector<sim::MacroRow> first_rows;
    const auto record = [&](const sim::MacroRow& row, const sim::Assembly& assembly) {
        if (!checked) first_rows.push_back(row);
        else if (observer.record) observer.record(row, assembly);
    };
    sim::UniaxialTest test(built.assembly, contact_choice(scenario, index), solver, scenario.test.uniaxial, built.frame, record, resumed);
    if (!resumed) check_steps_reach_the_end(scenario, test.so_far().time_step);
    checked = true;
    for (const sim::MacroRow& row : first_rows) record(row, built.assembly);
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
    const sim::Contacts& contacts = built.assembly.state.contacts;
    curve.contacts = contacts.size();
    for (const sim::ContactState& s : contacts.state) (s.mode == sim::ContactMode::frictional ? curve.frictional : curve.bonded)++;
    if (curve.result.first_crack.contact >= 0) {
        const std::int32_t c = curve.result.first_crack.contact;
        curve.first_crack_row = std::min(built.row[contacts.i[c]], built.row[contacts.j[c]]);
    }
    measure(curve, scenario);
    return curve;
}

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
    return {&configuration_task_kind, out.bytes(), {}};
}

namespace {

std::string run_configuration_task(const std::string& input, const std::filesystem::path&) {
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

}  // namespace

const TaskKind configuration_task_kind{"configuration", run_configuration_task};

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

}  // namespace rockdem::workbench
