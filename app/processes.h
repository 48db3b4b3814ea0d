// The processes `nullspace` runs on: under `mpirun` (built with
// NULLSPACE_MPI) every process joins one MPI job and base/communicator.h's
// World() spans them; otherwise there is one process, as always.
#ifndef NULLSPACE_APP_PROCESSES_H_
#define NULLSPACE_APP_PROCESSES_H_

#include <exception>
#include <memory>

#include "base/communicator.h"

namespace nullspace {

class Processes {
 public:
  // Joins the MPI job when the environment says mpirun (or srun) started
  // this process; a plain start stays one process and never loads MPI.
  Processes(int* argc, char*** argv);
  ~Processes();
  Processes(const Processes&) = delete;
  Processes& operator=(const Processes&) = delete;

  // Whether this process prints the error `e` that ends it: one line for
  // the job, so rank 0 prints errors every process shares (SharedError).
  bool PrintsError(const std::exception& e) const;
  // After an error that only this process has (outside World().Agree),
  // ends the whole job (MPI_Abort) so that no process waits for this one.
  void EndJobAfter(const std::exception& e);

 private:
  std::unique_ptr<internal::Communicator> world_;
};

}  // namespace nullspace

#endif  // NULLSPACE_APP_PROCESSES_H_
