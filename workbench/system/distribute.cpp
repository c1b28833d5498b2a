#include "workbench/system/distribute.h"

#include <chrono>
#include <stdexcept>

namespace rockdem::workbench {

namespace {

Cluster* installed = nullptr;
thread_local bool inside_task = false;

}  // namespace

void install_cluster(Cluster* cluster) { installed = cluster; }

int cluster_ranks() { return installed ? installed->ranks() : 1; }

TaskOutcome run_as_task(const std::function<std::string()>& work) {
    TaskOutcome outcome;
    const auto start = std::chrono::steady_clock::now();
    const bool outer = inside_task;
    inside_task = true;
    try {
        outcome.value = work();
    } catch (const std::exception& e) {
        outcome.error = e.what();
    }
    inside_task = outer;
    outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return outcome;
}

TaskOutcome run_task(const Task& task, const std::filesystem::path& folder) {
    return run_as_task([&] { return task.kind->run(task.input, folder); });
}

std::vector<TaskOutcome> run_tasks(const std::vector<Task>& tasks, const TaskStarting& starting, const FirstTask& first) {
    if (installed && installed->ranks() > 1 && !inside_task && tasks.size() > 1) return installed->run(tasks, first, starting);
    std::vector<TaskOutcome> outcomes;
    for (std::size_t k = 0; k < tasks.size(); ++k) {
        if (starting) starting(k, 0);
        outcomes.push_back(k == 0 && first ? run_as_task(first) : run_task(tasks[k], tasks[k].folder));
    }
    return outcomes;
}

void throw_first_error(const std::vector<TaskOutcome>& outcomes, const std::function<std::string(std::size_t)>& what) {
    for (std::size_t k = 0; k < outcomes.size(); ++k)
        if (!outcomes[k].error.empty()) throw std::runtime_error(what(k) + outcomes[k].error);
}

}  // namespace rockdem::workbench
