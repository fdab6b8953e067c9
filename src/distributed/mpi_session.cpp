// MPI start and end, and what a process knows of its launch.
#include "distributed/mpi_session.h"

#include <cstdlib>
#include <string>

#include "core/error.h"

#ifdef VMLS_HAVE_MPI
#include <mpi.h>
#endif

namespace vmls {
namespace {

const MpiSession* g_current = nullptr;

int envInt(const char* name, int fallback) {
    const char* v = std::getenv(name);
    if (!v || !*v) return fallback;
    char* end = nullptr;
    const long n = std::strtol(v, &end, 10);
    return end && *end == '\0' && n >= 0 ? int(n) : fallback;
}

/// The launch's rank count by the launcher's environment; 0 when not launched by one.
int launchedRanks() {
    for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", "MPI_LOCALNRANKS"})
        if (const int n = envInt(name, 0); n > 0) return n;
    if (std::getenv("PMIX_RANK")) return 1;
    if (std::getenv("SLURM_STEP_ID") && std::getenv("SLURM_NTASKS"))
        return envInt("SLURM_NTASKS", 0);
    return 0;
}

}  // namespace

bool mpiAvailable() {
#ifdef VMLS_HAVE_MPI
    return true;
#else
    return false;
#endif
}

MpiSession::MpiSession(int& argc, char**& argv) {
    g_current = this;
    const int launched = launchedRanks();
    if (launched == 0) return;
#ifdef VMLS_HAVE_MPI
    int provided = 0;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
    m_active = true;
    MPI_Comm_rank(MPI_COMM_WORLD, &m_rank);
    MPI_Comm_size(MPI_COMM_WORLD, &m_size);
    m_localRank = envInt("OMPI_COMM_WORLD_LOCAL_RANK", envInt("SLURM_LOCALID", 0));
#else
    (void)argc;
    (void)argv;
    if (launched > 1)
        fail("this vmls was built without MPI (CMake did not find it; Debian: libopenmpi-dev), "
             "so it cannot run as one of ", launched, " ranks; run it without mpirun");
#endif
}

MpiSession::~MpiSession() {
#ifdef VMLS_HAVE_MPI
    if (m_active) MPI_Finalize();
#endif
    g_current = nullptr;
}

const MpiSession& MpiSession::current() {
    static const MpiSession single;  // where main made none (tests): one rank, no MPI
    return g_current ? *g_current : single;
}

void MpiSession::abort(int code) const {
#ifdef VMLS_HAVE_MPI
    if (m_active && m_size > 1) MPI_Abort(MPI_COMM_WORLD, code);
#else
    (void)code;
#endif
}

std::string MpiSession::prefix() const {
    return m_size > 1 ? cat("rank ", m_rank, " of ", m_size, ": ") : std::string();
}

}  // namespace vmls
