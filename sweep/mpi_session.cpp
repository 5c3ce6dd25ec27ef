#include "sweep/mpi_session.h"

#include <mpi.h>

#include <climits>
#include <cstdlib>

#include "core/check.h"

namespace vpsim::sweep {

bool MpiSession::LaunchedByMpirun() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr ||
         std::getenv("PMI_SIZE") != nullptr;
}

MpiSession::MpiSession() {
  if (!LaunchedByMpirun()) return;
  int initialised = 0;
  MPI_Initialized(&initialised);
  VPSIM_CHECK_MSG(initialised == 0, "one MpiSession per process");
  MPI_Init(nullptr, nullptr);
  active_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() {
  if (active_) MPI_Finalize();
}

std::string MpiSession::Broadcast(const std::string& text) const {
  if (!active_) return text;
  VPSIM_CHECK(text.size() < size_t(INT_MAX));
  int n = int(text.size());
  MPI_Bcast(&n, 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::string out = rank_ == 0 ? text : std::string(size_t(n), '\0');
  if (n > 0) MPI_Bcast(out.data(), n, MPI_CHAR, 0, MPI_COMM_WORLD);
  return out;
}

std::vector<std::string> MpiSession::Gather(const std::string& text) const {
  if (!active_) return {text};
  VPSIM_CHECK_MSG(text.size() < size_t(INT_MAX),
                  "a rank's sweep results over 2 GB");
  const int n = int(text.size());
  std::vector<int> sizes(rank_ == 0 ? size_t(size_) : 0);
  MPI_Gather(&n, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::vector<int> offsets(sizes.size());
  long long total = 0;
  for (size_t r = 0; r < sizes.size(); ++r) {
    offsets[r] = int(total);
    total += sizes[r];
    VPSIM_CHECK_MSG(total < INT_MAX, "the gathered sweep results over 2 GB");
  }
  std::string all(size_t(total), '\0');
  MPI_Gatherv(text.data(), n, MPI_CHAR, all.data(), sizes.data(),
              offsets.data(), MPI_CHAR, 0, MPI_COMM_WORLD);
  std::vector<std::string> out;
  for (size_t r = 0; r < sizes.size(); ++r) {
    out.push_back(all.substr(size_t(offsets[r]), size_t(sizes[r])));
  }
  return out;
}

}  // namespace vpsim::sweep
