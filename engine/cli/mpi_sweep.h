// `mpirun -np N isoring sweep ...`: one sweep over N processes, on one host or many. Rank 0 plans the
// points, owns the sweep folder (engine/sweep_folder.h) and hands out batches of points that share
// their expensive nodes (engine/sweep_batches.h) to whichever rank asks, itself included; every rank
// runs its batches with oneTBB on its own cores (run_points) and sends each finished row to rank 0,
// which alone writes the results. Messages go both ways at least once a second, so a rank that stops
// answering for --rank-timeout seconds is taken for dead (its unfinished points go to the others), and
// a worker whose rank 0 is silent that long gives up, rather than anyone waiting forever.
#pragma once

#include "engine/sweep.h"

#include <string>

namespace isoring::cli {

// From the launcher's environment (mpirun, srun), before MPI starts: how many processes the launch has
// (0: not launched by MPI; -1: by MPI, the size not yet known) and this one's rank.
int mpi_launch_size();
int mpi_launch_rank();

#if ISORING_HAVE_MPI
// MPI for the life of the object.
class MpiWorld {
 public:
  MpiWorld();
  ~MpiWorld();
  MpiWorld(const MpiWorld&) = delete;
  MpiWorld& operator=(const MpiWorld&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  // Rank 0: tells the other ranks, which wait for a sweep, that none is coming (a bad graph, --dry-run,
  // a folder in use) and to exit with `exit_code`; nothing once a sweep went out to them.
  void release(int exit_code);
  void mark_released() { released_ = true; }
  // MPI_Finalize waits for every rank, and one taken for dead may never come: leave without it.
  void skip_finalize() { finalize_ = false; }

 private:
  int rank_ = 0, size_ = 1;
  bool released_ = false, finalize_ = true;
};

// Rank 0: runs the sweep over every rank; what run_sweep does for one process, with the summary's
// ranks and one_process_computations filled in.
engine::SweepSummary run_sweep_on_ranks(MpiWorld& world, const engine::SweepPlan& plan,
                                        const engine::SweepOptions& options, double rank_timeout);

// Ranks above 0: waits for rank 0's go, which brings the sweep's arguments and folder; plans the same
// sweep with `plan_sweep` and runs the batches rank 0 hands out until none is left. Returns the exit code.
int serve_sweep(MpiWorld& world, const std::string& file, engine::SweepOptions options, double rank_timeout);
#endif

}  // namespace isoring::cli
