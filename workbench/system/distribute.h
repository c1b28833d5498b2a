// Independent runs handed out to the ranks of an MPI job (docs/cluster.md), or run here one
// after another. Either way each task's result comes back in task order, so the outputs do not
// depend on who ran what. The MPI side lives in the program (mpi_cluster.h); this library only
// sees a Cluster, so the tests and the Python module neither link nor start MPI.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace rockdem::workbench {

// What a task is: its name (what travels to another rank, which finds the kind in the task
// table it was handed) and its runner: the kind's encoding of what to run in, of what it
// measured out, its files into `folder`. The rooms above define the kinds; this one calls them.
struct TaskKind {
    const char* name;
    std::string (*run)(const std::string& input, const std::filesystem::path& folder);
};
using TaskTable = std::vector<const TaskKind*>;

struct Task {
    const TaskKind* kind = nullptr;
    std::string input;              // the kind's encoding of what to run
    std::filesystem::path folder;   // where its files go (empty: it writes none)
};

struct TaskOutcome {
    std::string value;  // the kind's encoding of what it measured
    std::string error;  // why it failed; empty if it did not
    int rank = 0;       // who ran it
    double seconds = 0; // its wall time there
};

// Hears of each task as it is handed out (on rank 0; calls never overlap).
using TaskStarting = std::function<void(std::size_t task, int rank)>;
// Runs task 0 on rank 0 in place of its kind's runner: for what cannot travel (an observer).
using FirstTask = std::function<std::string()>;

// The ranks of an MPI job, as rank 0 sees them.
class Cluster {
public:
    virtual ~Cluster() = default;
    virtual int ranks() const = 0;
    // Every task once, task 0 here (through `first` if given), the others on whichever rank is
    // free next, rank 0 included; files a task writes elsewhere land in its folder here.
    virtual std::vector<TaskOutcome> run(const std::vector<Task>& tasks, const FirstTask& first, const TaskStarting& starting) = 0;
};

// The cluster rank 0 hands tasks to (none: every task runs here).
void install_cluster(Cluster* cluster);
int cluster_ranks();  // 1 without a cluster

// Every task, over the cluster when there is one and this is not itself inside a task (a
// nested run goes on where its task runs).
std::vector<TaskOutcome> run_tasks(const std::vector<Task>& tasks, const TaskStarting& starting = {}, const FirstTask& first = {});

// One task on this rank: its kind's runner writing into `folder`, a failure as its error.
TaskOutcome run_task(const Task& task, const std::filesystem::path& folder);
// Runs `work` as a task would (nested run_tasks go on here); its exception as the error.
TaskOutcome run_as_task(const std::function<std::string()>& work);

// Throws the first failed task's error (std::runtime_error), prefixed by `what(task)`.
void throw_first_error(const std::vector<TaskOutcome>& outcomes, const std::function<std::string(std::size_t)>& what);

}  // namespace rockdem::workbench
