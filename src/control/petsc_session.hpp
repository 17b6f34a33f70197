#pragma once
// PETSc (and, through it, MPI) initialisation for the PETSc linear-solver backend.
//
// Two ways in, both once per process:
//   * explicit: an application creates one `PetscSession session(argc, argv);` at the top of
//     main(). PETSc then sees the command line, so options such as
//     `-madcones_ksp_type cg -madcones_pc_type gamg` reach its options database, and the
//     session finalises PETSc (and MPI, if PETSc started it) when it goes out of scope.
//   * implicit: PetscBackend::setup() calls PetscSession::ensure_initialized(), which
//     initialises PETSc without a command line and finalises it at exit (std::atexit).
// Either way PETSc reads the PETSC_OPTIONS environment variable and its usual option files,
// prints no banner, and works in a plain `./prog` (one process, no mpirun) as well as under
// `mpirun -n N`. If PETSc was already initialised by someone else it is left alone (a
// session's argv is then added to the options database), and finalisation stays theirs.
//
// While the control module owns the initialisation, PETSc's error handler is replaced by one
// that records the error message instead of printing a traceback; MADCONES_PETSC_CHECK turns
// every non-zero PETSc error code into a std::runtime_error carrying that message.
namespace madcones::control {

class PetscSession {
public:
    PetscSession();                          // no command line (PETSC_OPTIONS still applies)
    PetscSession(int& argc, char**& argv);   // argv's options go to PETSc's options database
    ~PetscSession();
    PetscSession(const PetscSession&) = delete;
    PetscSession& operator=(const PetscSession&) = delete;

    // True if this object initialised PETSc and will finalise it.
    bool owns_initialization() const { return owns_; }

    // Initialises PETSc if nobody has (finalised at exit). Throws std::runtime_error if PETSc
    // was already finalised in this process (it cannot be initialised twice).
    static void ensure_initialized();
    static bool is_initialized();  // initialised and not yet finalised
    static int rank();             // in PETSC_COMM_WORLD (initialises PETSc if needed)
    static int size();

private:
    void start(int* argc, char*** argv);
    bool owns_ = false;
};

namespace detail {
// Throws std::runtime_error if code (a PetscErrorCode) is non-zero.
void check_petsc(int code, const char* call, const char* file, int line);
}  // namespace detail

}  // namespace madcones::control

#define MADCONES_PETSC_CHECK(...) \
    ::madcones::control::detail::check_petsc((__VA_ARGS__), #__VA_ARGS__, __FILE__, __LINE__)
