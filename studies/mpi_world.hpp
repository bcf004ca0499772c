// The MPI world of a study run under mpirun (each rank takes a share of the runs, rank 0 reports), or a
// world of one when the runner was started without mpirun.
#pragma once
#include <mpi.h>

#include <cstdio>
#include <cstdlib>
#include <exception>

namespace magpile::studies::detail {

struct MpiWorld {
  int rank = 0, size = 1;
  bool active = false;
  MpiWorld() {
    // Only when launched by mpirun: a plain run stays a plain process.
    if (!std::getenv("OMPI_COMM_WORLD_SIZE") && !std::getenv("PMI_SIZE")) return;
    int init = 0;
    MPI_Initialized(&init);
    if (!init) MPI_Init(nullptr, nullptr);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    active = true;
  }
  void barrier() const { if (active) MPI_Barrier(MPI_COMM_WORLD); }
  int broadcast(int v) const {  // rank 0's v on every rank
    if (active) MPI_Bcast(&v, 1, MPI_INT, 0, MPI_COMM_WORLD);
    return v;
  }
  // A rank that fails ends the whole job: the others would wait for it at the next barrier forever.
  void fail(const std::exception& e, int code) const {
    if (!active || size < 2) return;
    std::fprintf(stderr, "magpile: rank %d of %d: %s\n", rank, size, e.what());
    std::fflush(stderr);
    MPI_Abort(MPI_COMM_WORLD, code);
  }
  ~MpiWorld() {
    int fin = 0;
    if (active && (MPI_Finalized(&fin), !fin)) MPI_Finalize();
  }
};

}  // namespace magpile::studies::detail
