// MPI for `drnsim sweep` (docs/scale-out.md): initialised only when an MPI launcher started the
// process, so a plain `drnsim` never touches MPI. Only this module includes <mpi.h>.
#pragma once

#include <string>

namespace drnsim::sweep {

/// Whether an MPI launcher started this process: OpenMPI's mpirun/mpiexec
/// (OMPI_COMM_WORLD_SIZE), a PMIx launcher such as `srun --mpi=pmix` (PMIX_RANK), or a PMI-1/2
/// launcher (PMI_SIZE, e.g. MPICH's Hydra or `srun --mpi=pmi2`).
bool LaunchedByMpi();

/// This process's rank as the launcher's environment gives it, readable before MPI_Init (so
/// that only rank 0 reports an input error every rank finds); 0 without a launcher.
int LauncherRank();

/// MPI for the lifetime of the object: MPI_Init_thread (MPI_THREAD_SERIALIZED: worker threads
/// call MPI one at a time) when LaunchedByMpi(), nothing otherwise; MPI_Finalize on
/// destruction. At most one per process.
class MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  bool active() const { return active_; }
  int rank() const { return rank_; }
  int size() const { return size_; }
  /// Several threads may call MPI (serialised by the caller), not only the main thread.
  bool threads_may_call() const { return serialized_; }
  /// Ends every rank of the job with `code` (MPI_Abort); for errors only one rank sees.
  [[noreturn]] void Abort(int code) const;

 private:
  bool active_ = false;
  bool serialized_ = true;
  int rank_ = 0;
  int size_ = 1;
};

}  // namespace drnsim::sweep
