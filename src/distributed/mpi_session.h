// The MPI session of one vmls process: started when the process was launched by mpirun/mpiexec
// (or srun), absent otherwise, so that one process without mpirun runs exactly as before.
#pragma once

#include <cstdint>
#include <string>

namespace vmls {

class MpiSession {
public:
    /// Initializes MPI when the environment says this process is one rank of a launch (Open
    /// MPI's OMPI_COMM_WORLD_SIZE, PMI_SIZE, PMIX_RANK or SLURM_NTASKS with a step); a build
    /// without MPI then fails with a clear message if the launch has more than one rank.
    MpiSession(int& argc, char**& argv);
    ~MpiSession();
    MpiSession(const MpiSession&) = delete;
    MpiSession& operator=(const MpiSession&) = delete;

    /// The session main made, or one rank of one without MPI where it made none.
    static const MpiSession& current();
    bool active() const { return m_active; }
    int rank() const { return m_rank; }
    int size() const { return m_size; }
    /// The rank among those on this node (OMPI_COMM_WORLD_LOCAL_RANK, SLURM_LOCALID), for the
    /// device a rank picks; 0 when not known.
    int localRank() const { return m_localRank; }
    /// Stops every rank after an error on this one (MPI_Abort); returns when MPI is not running.
    void abort(int code) const;
    /// "rank R of N: " where more than one rank runs, else "".
    std::string prefix() const;

private:
    MpiSession() = default;
    bool m_active = false;
    int m_rank = 0, m_size = 1, m_localRank = 0;
};

/// Whether this build can run under MPI (CMake found it).
bool mpiAvailable();

}  // namespace vmls
