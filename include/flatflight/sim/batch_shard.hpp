#pragma once
// A Monte Carlo study split across processes: under `mpirun -n K`, rank r flies the r-th of
// K contiguous shares of the trials and rank 0 gathers every outcome in trial order. Trial
// i's outcome depends on (seed, i) only (sim/monte_carlo.hpp), so rank 0 holds the same
// outcomes, bit for bit, for any K.
//
// MPI is an optional component (CMake option FLATFLIGHT_MPI, on when MPI is found). Without
// it, or in a process that mpirun did not start, a session is one process, rank 0 of 1, and
// MPI is never initialised.
#include <utility>
#include <vector>

#include "flatflight/sim/monte_carlo.hpp"

namespace flatflight::sim {

// Whether this build has the MPI component.
bool mpi_built_in();

class ShardSession {
 public:
  // Initialises MPI when built with it and started by an MPI launcher (mpirun, srun).
  ShardSession();
  // Finalises MPI. Left by an exception before the outcomes were gathered, it aborts the
  // whole job instead (the other ranks would wait for this one for ever).
  ~ShardSession();
  ShardSession(const ShardSession&) = delete;
  ShardSession& operator=(const ShardSession&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }

  // This rank's trials [first, last) of `trials`: shares differ in size by at most one.
  std::pair<long, long> share(long trials) const;
  // Every rank passes the outcomes of its share; rank 0 gets all `trials` outcomes in trial
  // order, the others an empty vector.
  std::vector<TrialOutcome> gather(const std::vector<TrialOutcome>& mine, long trials);

 private:
  int rank_ = 0, size_ = 1;
  bool owns_mpi_ = false, gathered_ = false;
};

}  // namespace flatflight::sim
