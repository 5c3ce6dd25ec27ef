// MPI for a sweep spread over ranks (`mpirun -n N vpsim sweep ...`): MPI is
// initialised only when the process was launched by mpirun (OpenMPI sets
// OMPI_COMM_WORLD_SIZE, PMI-based launchers PMI_SIZE), so a plain `vpsim`
// never touches MPI. Without it the session is one rank of one.
//
// The collective calls must be made by every rank, in the same order.
#ifndef VPSIM_SWEEP_MPI_SESSION_H_
#define VPSIM_SWEEP_MPI_SESSION_H_

#include <string>
#include <vector>

namespace vpsim::sweep {

class MpiSession {
 public:
  // MPI_Init when LaunchedByMpirun(); MPI_Finalize in the destructor.
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  static bool LaunchedByMpirun();

  bool active() const { return active_; }
  int rank() const { return rank_; }
  int size() const { return size_; }

  // Rank 0's `text` on every rank.
  std::string Broadcast(const std::string& text) const;
  // On rank 0, every rank's `text` in rank order; empty on the others.
  std::vector<std::string> Gather(const std::string& text) const;

 private:
  bool active_ = false;
  int rank_ = 0;
  int size_ = 1;
};

}  // namespace vpsim::sweep

#endif  // VPSIM_SWEEP_MPI_SESSION_H_
