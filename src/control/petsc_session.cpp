#include "control/petsc_session.hpp"

#include <petscsys.h>

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace madcones::control {

namespace {

// The message of the error currently propagating out of PETSc (recorded by the handler
// below at the point where PETSc raised it; PETSc then unwinds with PETSC_ERROR_REPEAT).
thread_local std::string captured_error;
bool handler_installed = false;

PetscErrorCode capture_error(MPI_Comm, int line, const char* function, const char* file, PetscErrorCode code,
                             PetscErrorType type, const char* message, void*) {
    if (type == PETSC_ERROR_INITIAL) {
        captured_error = (message && *message) ? message : "";
        while (!captured_error.empty() && (captured_error.back() == '\n' || captured_error.back() == ' '))
            captured_error.pop_back();
        captured_error += std::string(" [raised in ") + (function ? function : "?") + "() at " + (file ? file : "?") +
                          ":" + std::to_string(line) + "]";
    }
    return code;
}

void install_error_handler() {
    if (handler_installed) return;
    MADCONES_PETSC_CHECK(PetscPushErrorHandler(capture_error, nullptr));
    handler_installed = true;
}

void finalize_at_exit() {
    PetscBool initialized = PETSC_FALSE, finalized = PETSC_FALSE;
    PetscInitialized(&initialized);
    PetscFinalized(&finalized);
    if (initialized && !finalized) PetscFinalize();
}

bool already_initialized() {
    PetscBool initialized = PETSC_FALSE, finalized = PETSC_FALSE;
    PetscInitialized(&initialized);
    PetscFinalized(&finalized);
    if (finalized)
        throw std::runtime_error("petsc: PETSc has already been finalised in this process and cannot be restarted");
    return initialized == PETSC_TRUE;
}

}  // namespace

namespace detail {

void check_petsc(int code, const char* call, const char* file, int line) {
    if (code == 0) return;
    std::string what = "petsc: error " + std::to_string(code) + " in " + call + " (" + file + ":" +
                       std::to_string(line) + ")";
    const char* generic = nullptr;
    if (PetscErrorMessage(code, &generic, nullptr) == 0 && generic) what += std::string(": ") + generic;
    if (!captured_error.empty()) {
        what += ": " + captured_error;
        captured_error.clear();
    }
    throw std::runtime_error(what);
}

}  // namespace detail

PetscSession::PetscSession() { start(nullptr, nullptr); }

PetscSession::PetscSession(int& argc, char**& argv) { start(&argc, &argv); }

void PetscSession::start(int* argc, char*** argv) {
    if (already_initialized()) {
        // Someone else initialised PETSc: add our command line to its options database.
        if (argc && argv && *argc > 1) MADCONES_PETSC_CHECK(PetscOptionsInsertArgs(nullptr, *argc - 1, *argv + 1));
        return;
    }
    // No help string: PETSc prints nothing at start-up (only with -help / -version).
    const PetscErrorCode code = PetscInitialize(argc, argv, nullptr, nullptr);
    if (code != 0) throw std::runtime_error("petsc: PetscInitialize failed with error " + std::to_string(code));
    owns_ = true;
    install_error_handler();
}

PetscSession::~PetscSession() {
    if (!owns_) return;
    PetscBool finalized = PETSC_FALSE;
    PetscFinalized(&finalized);
    if (finalized) return;
    if (handler_installed) {
        PetscPopErrorHandler();
        handler_installed = false;
    }
    PetscFinalize();  // errors cannot be reported from a destructor
}

void PetscSession::ensure_initialized() {
    if (already_initialized()) return;
    const PetscErrorCode code = PetscInitializeNoArguments();
    if (code != 0) throw std::runtime_error("petsc: PetscInitialize failed with error " + std::to_string(code));
    install_error_handler();
    std::atexit(finalize_at_exit);
}

bool PetscSession::is_initialized() {
    PetscBool initialized = PETSC_FALSE, finalized = PETSC_FALSE;
    PetscInitialized(&initialized);
    PetscFinalized(&finalized);
    return initialized && !finalized;
}

int PetscSession::rank() {
    ensure_initialized();
    PetscMPIInt r = 0;
    if (MPI_Comm_rank(PETSC_COMM_WORLD, &r) != MPI_SUCCESS) throw std::runtime_error("petsc: MPI_Comm_rank failed");
    return r;
}

int PetscSession::size() {
    ensure_initialized();
    PetscMPIInt s = 1;
    if (MPI_Comm_size(PETSC_COMM_WORLD, &s) != MPI_SUCCESS) throw std::runtime_error("petsc: MPI_Comm_size failed");
    return s;
}

}  // namespace madcones::control
