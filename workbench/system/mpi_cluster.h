// The ranks of an MPI job as a Cluster (distribute.h): rank 0 runs the command and hands its
// tasks out; every other rank only serves tasks. Built into the program when CMake finds MPI
// (Debian's libopenmpi-dev); docs/cluster.md.
#pragma once

#include "workbench/system/distribute.h"

#include <string>
#include <vector>

namespace rockdem::workbench {

// Whether mpirun or srun started this process (a rank in its environment): only then is MPI
// started, so a plain `rockdem` never pays for it.
bool launched_by_mpi();

// The MPI library, for `rockdem --version`.
std::string mpi_library_version();

class MpiCluster final : public Cluster {
public:
    // `kinds`: every kind of task a worker may be handed (looked up by name there).
    MpiCluster(int& argc, char**& argv, TaskTable kinds);
    ~MpiCluster() override;  // rank 0 stops every worker; then MPI ends on every rank
    MpiCluster(const MpiCluster&) = delete;
    MpiCluster& operator=(const MpiCluster&) = delete;

    int rank() const { return rank_; }
    int ranks() const override { return size_; }
    // A worker's whole life: tasks from rank 0 until it says stop. The exit status.
    int serve();
    std::vector<TaskOutcome> run(const std::vector<Task>& tasks, const FirstTask& first, const TaskStarting& starting) override;

private:
    TaskTable kinds_;
    int rank_ = 0, size_ = 1;
    std::vector<int> idle_;  // rank 0: workers known to wait for a task
    // Rank 0's account of the job, printed at its end (the bench reads it): tasks, those
    // other ranks ran, their wall time in all, and the bytes and time of taking their results.
    std::size_t tasks_ = 0, remote_tasks_ = 0, gathered_bytes_ = 0;
    double task_seconds_ = 0.0, gather_seconds_ = 0.0;
};

}  // namespace rockdem::workbench
