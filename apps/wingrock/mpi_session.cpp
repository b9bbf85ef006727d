#include "wingrock/mpi_session.hpp"

#include <cstdlib>
#include <stdexcept>
#include <string>

#include <mpi.h>

namespace wingrock::cli {

namespace {

void check(int code, const char* what) {
  if (code != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + what + " failed");
}

}  // namespace

bool launched_by_mpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(name)) return true;
  return false;
}

struct MpiSession::Window {
  MPI_Win win = MPI_WIN_NULL;
  std::int64_t* base = nullptr;
};

MpiSession::MpiSession() {
  if (!launched_by_mpi()) return;
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) {
    int provided = 0;
    check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  }
  active_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &node);
  MPI_Comm_size(node, &local_size_);
  MPI_Comm_free(&node);
  window_ = std::make_unique<Window>();
  const MPI_Aint bytes = rank_ == 0 ? static_cast<MPI_Aint>(sizeof(std::int64_t)) : 0;
  check(MPI_Win_allocate(bytes, sizeof(std::int64_t), MPI_INFO_NULL, MPI_COMM_WORLD, &window_->base, &window_->win),
        "MPI_Win_allocate");
  if (rank_ == 0) {
    MPI_Win_lock(MPI_LOCK_EXCLUSIVE, 0, 0, window_->win);
    *window_->base = 0;
    MPI_Win_unlock(0, window_->win);
  }
  MPI_Barrier(MPI_COMM_WORLD);
}

MpiSession::~MpiSession() {
  if (!active_) return;
  if (window_ && window_->win != MPI_WIN_NULL) MPI_Win_free(&window_->win);
  int finalised = 0;
  MPI_Finalized(&finalised);
  if (!finalised) MPI_Finalize();
}

std::int64_t MpiSession::next_index() {
  if (!active_) return serial_counter_++;
  const std::int64_t one = 1;
  std::int64_t previous = 0;
  MPI_Win_lock(MPI_LOCK_SHARED, 0, 0, window_->win);
  check(MPI_Fetch_and_op(&one, &previous, MPI_INT64_T, 0, 0, MPI_SUM, window_->win), "MPI_Fetch_and_op");
  MPI_Win_unlock(0, window_->win);
  return previous;
}

void MpiSession::barrier() {
  if (active_) MPI_Barrier(MPI_COMM_WORLD);
}

void MpiSession::abort(int code) {
  if (active_) MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}

std::int64_t MpiSession::sum(std::int64_t value) {
  if (!active_) return value;
  std::int64_t total = 0;
  MPI_Allreduce(&value, &total, 1, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
  return total;
}

}  // namespace wingrock::cli
