#include "flatflight/sim/batch_shard.hpp"

#include <cstdlib>
#include <exception>
#include <limits>
#include <string>
#include <type_traits>

#include "flatflight/error.hpp"

#if defined(FLATFLIGHT_HAVE_MPI)
#include <mpi.h>
#endif

namespace flatflight::sim {

namespace {

// Outcomes travel as raw bytes; the ranks of one job run the same binary.
static_assert(std::is_trivially_copyable_v<TrialOutcome>);

// floor(trials r / size) without overflow: the first trial of rank r's share.
long share_start(long trials, long r, long size) {
  return trials / size * r + trials % size * r / size;
}

#if defined(FLATFLIGHT_HAVE_MPI)
// Open MPI, MPICH / Hydra and PMIx launchers (mpirun, mpiexec, srun) set one of these.
bool started_by_launcher() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) {
    if (std::getenv(name) != nullptr) return true;
  }
  return false;
}
#endif

}  // namespace

bool mpi_built_in() {
#if defined(FLATFLIGHT_HAVE_MPI)
  return true;
#else
  return false;
#endif
}

ShardSession::ShardSession() {
#if defined(FLATFLIGHT_HAVE_MPI)
  if (!started_by_launcher()) return;
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (!initialized) {
    MPI_Init(nullptr, nullptr);
    owns_mpi_ = true;
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
#endif
}

ShardSession::~ShardSession() {
#if defined(FLATFLIGHT_HAVE_MPI)
  if (!owns_mpi_) return;
  if (std::uncaught_exceptions() > 0 && size_ > 1 && !gathered_) MPI_Abort(MPI_COMM_WORLD, 1);
  MPI_Finalize();
#endif
}

std::pair<long, long> ShardSession::share(long trials) const {
  return {share_start(trials, rank_, size_), share_start(trials, rank_ + 1, size_)};
}

std::vector<TrialOutcome> ShardSession::gather(const std::vector<TrialOutcome>& mine, long trials) {
  if (trials < 0 || trials > std::numeric_limits<int>::max()) {
    throw InputError("trials", "a sharded study holds at most " +
                                   std::to_string(std::numeric_limits<int>::max()) + " trials");
  }
  const auto [first, last] = share(trials);
  if (static_cast<long>(mine.size()) != last - first) {
    throw InputError("outcomes", "rank " + std::to_string(rank_) + " holds " +
                                     std::to_string(mine.size()) + " outcomes for a share of " +
                                     std::to_string(last - first));
  }
  if (size_ == 1) {
    gathered_ = true;
    return mine;
  }
#if defined(FLATFLIGHT_HAVE_MPI)
  MPI_Datatype outcome;
  MPI_Type_contiguous(static_cast<int>(sizeof(TrialOutcome)), MPI_BYTE, &outcome);
  MPI_Type_commit(&outcome);
  std::vector<int> counts, displacements;
  std::vector<TrialOutcome> all;
  if (rank_ == 0) {
    all.resize(static_cast<std::size_t>(trials));
    for (int r = 0; r < size_; ++r) {
      const long a = share_start(trials, r, size_), b = share_start(trials, r + 1, size_);
      counts.push_back(static_cast<int>(b - a));
      displacements.push_back(static_cast<int>(a));
    }
  }
  MPI_Gatherv(mine.data(), static_cast<int>(mine.size()), outcome, all.data(), counts.data(),
              displacements.data(), outcome, 0, MPI_COMM_WORLD);
  MPI_Type_free(&outcome);
  gathered_ = true;
  return all;
#else
  return mine;
#endif
}

}  // namespace flatflight::sim
