#pragma once
// MpiSession: MPI for commands that distribute work over ranks (wingrock campaign), initialised only when
// the process was started by an MPI launcher (mpirun/mpiexec of Open MPI, or a PMI/PMIx launcher such as
// Slurm's srun). A plain run stays serial and needs no MPI runtime at all (no singleton start-up).
//
// Work distribution is a shared counter on rank 0 in an MPI window, advanced with MPI_Fetch_and_op under a
// passive-target lock: a rank that finishes a case takes the next index without rank 0 having to answer
// (rank 0 runs cases too), which keeps all ranks busy when cases differ in cost.

#include <cstdint>
#include <memory>

namespace wingrock::cli {

class MpiSession {
 public:
  MpiSession();  // MPI_Init_thread(FUNNELED) when launched by an MPI launcher; else serial (rank 0 of 1)
  ~MpiSession();  // MPI_Finalize when initialised here
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  bool active() const { return active_; }
  int rank() const { return rank_; }
  int size() const { return size_; }
  int local_size() const { return local_size_; }  // ranks on this node (threads per rank = cores / this)

  // The next value of the shared counter (0, 1, 2, ... across all ranks, each value handed out once).
  std::int64_t next_index();
  void barrier();
  // Ends every rank (MPI_Abort) — for a stop that cannot wait for the others (an interrupt); serial: exit.
  [[noreturn]] void abort(int code);
  // Sum of `value` over ranks, on every rank.
  std::int64_t sum(std::int64_t value);

 private:
  struct Window;
  bool active_ = false;
  int rank_ = 0, size_ = 1, local_size_ = 1;
  std::int64_t serial_counter_ = 0;
  std::unique_ptr<Window> window_;
};

// True when the environment shows an MPI launcher started this process.
bool launched_by_mpi();

}  // namespace wingrock::cli
