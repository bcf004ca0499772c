#include "continuum/petsc_session.hpp"

#include <sys/resource.h>

#include <cstdlib>

#include <petscsys.h>

#include "continuum/check.hpp"

namespace magpile::continuum {

namespace {
// Open MPI's PMIx keeps a job's data in shared-memory files (its dstore); under a file-size limit
// (ulimit -f) they cannot grow and MPI_Init aborts with "OUT-OF-RESOURCE", before magpile can say
// anything. The hash store keeps the same data in the process's memory. A choice already made in the
// environment (or by mpirun, whose server owns the store) is left alone.
void keep_mpi_job_data_in_memory_under_a_file_size_limit() {
  rlimit lim{};
  if (::getrlimit(RLIMIT_FSIZE, &lim) == 0 && lim.rlim_cur != RLIM_INFINITY) ::setenv("PMIX_MCA_gds", "hash", 0);
}
}  // namespace

PetscSession::PetscSession() {
  PetscBool init = PETSC_FALSE;
  check(PetscInitialized(&init), "PetscInitialized", Lib::Petsc);
  if (init) return;
  keep_mpi_job_data_in_memory_under_a_file_size_limit();
  // No command-line options: magpile's parameters come from its own schema; PETSC_OPTIONS still works.
  check(PetscInitializeNoArguments(), "PetscInitializeNoArguments", Lib::Petsc);
  owner_ = true;
}

PetscSession::~PetscSession() {
  if (owner_) PetscFinalize();
}

int PetscSession::rank() {
  int r = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &r);
  return r;
}
int PetscSession::size() {
  int s = 1;
  MPI_Comm_size(PETSC_COMM_WORLD, &s);
  return s;
}

}  // namespace magpile::continuum

namespace magpile::continuum {
void ensure_petsc() { static PetscSession session; }
}  // namespace magpile::continuum
