#include "claydem/calibrate/distributed.h"

#include <cstdint>
#include <cstdlib>

#ifdef CLAYDEM_HAVE_MPI
#include <mpi.h>
#endif

namespace claydem::calibrate {

namespace {
Ranks g_ranks;
[[maybe_unused]] bool g_started = false;  // (used with MPI only)
}  // namespace

const Ranks& ranks() {
  return g_ranks;
}

Ranks start_ranks(int* argc, char*** argv) {
#ifdef CLAYDEM_HAVE_MPI
  const bool launched =
      std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK");
  if (launched && !g_started) {
    MPI_Init(argc, argv);
    g_started = true;
    MPI_Comm_rank(MPI_COMM_WORLD, &g_ranks.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &g_ranks.size);
  }
#else
  (void)argc;
  (void)argv;
#endif
  return g_ranks;
}

void stop_ranks() {
#ifdef CLAYDEM_HAVE_MPI
  if (g_started) MPI_Finalize();
  g_started = false;
#endif
}

void abort_ranks(int code) {
#ifdef CLAYDEM_HAVE_MPI
  if (g_started && g_ranks.size > 1) MPI_Abort(MPI_COMM_WORLD, code);
#endif
  (void)code;
}

std::string share(const std::string& msg) {
#ifdef CLAYDEM_HAVE_MPI
  if (g_ranks.size > 1) {
    uint64_t n = msg.size();
    MPI_Bcast(&n, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
    std::string s = g_ranks.rank == 0 ? msg : std::string(n, '\0');
    MPI_Bcast(s.data(), static_cast<int>(n), MPI_CHAR, 0, MPI_COMM_WORLD);
    return s;
  }
#endif
  return msg;
}

std::vector<std::string> collect(const std::string& msg) {
#ifdef CLAYDEM_HAVE_MPI
  if (g_ranks.size > 1) {
    if (g_ranks.rank != 0) {
      const uint64_t n = msg.size();
      MPI_Send(&n, 1, MPI_UINT64_T, 0, 1, MPI_COMM_WORLD);
      MPI_Send(msg.data(), static_cast<int>(n), MPI_CHAR, 0, 2, MPI_COMM_WORLD);
      return {};
    }
    std::vector<std::string> all{msg};
    for (int r = 1; r < g_ranks.size; ++r) {
      uint64_t n = 0;
      MPI_Recv(&n, 1, MPI_UINT64_T, r, 1, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      std::string s(n, '\0');
      MPI_Recv(s.data(), static_cast<int>(n), MPI_CHAR, r, 2, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      all.push_back(std::move(s));
    }
    return all;
  }
#endif
  return {msg};
}

}  // namespace claydem::calibrate
