// Tasks (workbench/distribute.h): each comes back in task order with its own failure, a
// cluster gets them only from outside a task, and what a rank sends of a run (its summary,
// a configuration's curve) reads back to the same bytes. Under mpirun: ctest -L mpi.
#include "workbench/run/checkpoint.h"
#include "workbench/system/distribute.h"
#include "workbench/studies/sweep.h"
#include "workbench/preset/scenario_reader.h"

#include <stdexcept>
#include <doctest/doctest.h>

#include <filesystem>
#include <string>
#include <vector>

using namespace rockdem::workbench;
namespace fs = std::filesystem;

namespace {

const std::string micro_preset = std::string(ROCKDEM_SOURCE_DIR) + "/presets/kimachi-sandstone-micro-traction.json";

fs::path scratch(const std::string& name) {
    const fs::path folder = fs::temp_directory_path() / ("rockdem-distribute-test-" + name);
    fs::remove_all(folder);
    return folder;
}

// Records what it is handed and runs it here, as rank 0 of a two-rank job would.
class RecordingCluster final : public Cluster {
public:
    int ranks() const override { return 2; }
    std::vector<TaskOutcome> run(const std::vector<Task>& tasks, const FirstTask& first, const TaskStarting&) override {
        handed += tasks.size();
        std::vector<TaskOutcome> outcomes;
        for (std::size_t k = 0; k < tasks.size(); ++k) outcomes.push_back(k == 0 && first ? run_as_task(first) : run_task(tasks[k], tasks[k].folder));
        return outcomes;
    }
    std::size_t handed = 0;
};

// A kind of task that always fails, with its reason.
const TaskKind failing_kind{"failing", [](const std::string&, const fs::path&) -> std::string {
    throw std::runtime_error("failed on purpose");
}};

}  // namespace

TEST_SUITE_BEGIN("unit");

TEST_CASE("tasks: results in task order – a failed one with its reason – the others complete") {
    const fs::path folder = scratch("order");
    const Scenario scenario = load_scenario(micro_preset);
    std::vector<Task> tasks = {member_task(scenario, folder / "a"), {&failing_kind, "", {}}, member_task(scenario, folder / "b")};
    tasks.push_back({&member_task_kind, tasks[0].input.substr(0, 10), folder / "truncated"});
    std::vector<std::size_t> started;
    const std::vector<TaskOutcome> outcomes = run_tasks(tasks, [&](std::size_t k, int rank) {
        started.push_back(k);
        CHECK(rank == 0);
    });
    REQUIRE(outcomes.size() == 4);
    CHECK(started == std::vector<std::size_t>{0, 1, 2, 3});
    CHECK(outcomes[0].error.empty());
    CHECK(outcomes[1].error == "failed on purpose");
    CHECK(outcomes[2].error.empty());
    INFO(outcomes[3].error);
    CHECK(outcomes[3].error.find("corrupted") != std::string::npos);
    CHECK(outcomes[0].value.size() > 1000);  // a summary and a curve
    CHECK(fs::exists(folder / "a" / "curve.csv"));
    CHECK(fs::exists(folder / "b" / "report.html"));
    CHECK_THROWS_WITH(throw_first_error(outcomes, [](std::size_t k) { return "task " + std::to_string(k) + ": "; }),
                      "task 1: failed on purpose");
    fs::remove_all(folder);
}

TEST_CASE("tasks: a cluster is handed a list only from outside a task – a task's own list runs where it is") {
    RecordingCluster cluster;
    install_cluster(&cluster);
    CHECK(cluster_ranks() == 2);
    const std::vector<Task> two = {{&failing_kind, "", {}}, {&failing_kind, "", {}}};
    run_tasks(two);
    CHECK(cluster.handed == 2);
    run_tasks({two.front()});  // a single task is not worth handing out
    CHECK(cluster.handed == 2);
    const TaskOutcome nested = run_as_task([&] {
        run_tasks(two);
        return std::string("done");
    });
    CHECK(nested.value == "done");
    CHECK(cluster.handed == 2);
    install_cluster(nullptr);
    CHECK(cluster_ranks() == 1);
}

TEST_CASE("tasks: a run's summary and a configuration's curve read back to the same bytes") {
    const fs::path folder = scratch("bytes");
    const std::string packing = std::string(ROCKDEM_SOURCE_DIR) + "/presets/tako-sandstone-irregular-traction.json";
    const Scenario scenario = load_scenario(packing, {{"specimen.columns", 6, "test"}, {"specimen.rows", 12, "test"},
                                                      {"specimen.configurations", 2, "test"}, {"output.frames", 0, "test"}});
    const TaskOutcome member = run_task(member_task(scenario, folder), folder);
    REQUIRE(member.error.empty());
    rockdem::sim::ByteReader in(member.value);
    std::string bytes;
    in.get(bytes);
    rockdem::sim::ByteReader summary_in(bytes);
    const RunSummary summary = summary_from_bytes(summary_in);
    CHECK(summary_in.done());
    CHECK(summary.configurations.size() == 2);
    CHECK(summary.statistics.count("peak_stress_pa") == 1);
    CHECK(summary.first_crack.has_value());
    CHECK(summary.measures.curve.young_modulus.has_value());
    CHECK(summary_bytes(summary) == bytes);

    const TaskOutcome configuration = run_task(configuration_task(scenario, 1, false), {});
    REQUIRE(configuration.error.empty());
    rockdem::sim::ByteReader curve_in(configuration.value);
    const AssemblyCurve curve = read_curve(curve_in);
    CHECK(curve_in.done());
    rockdem::sim::ByteWriter again;
    write_curve(again, curve);
    CHECK(again.bytes() == configuration.value);
    CHECK(curve.result.rows.size() > 10);
    fs::remove_all(folder);
}

TEST_SUITE_END();
