// Catch2 main of the test executables that run under mpirun (test_control_petsc,
// test_distributed). PETSc must be initialised before the tests and finalised after them, so
// they cannot use the shared test_main object.
//
//   test_X [catch options] [-- petsc options]
//
// Arguments after "--" go to PETSc only (PETSC_OPTIONS works too). Under mpirun every rank
// runs every test (collectively); rank 0 prints Catch's report, other ranks write
// theirs to a temporary file that is printed only if that rank failed. The exit code is the
// worst over all ranks.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>
#include <petscsys.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "control/petsc_session.hpp"

int main(int argc, char** argv) {
    std::vector<char*> catch_args{argv[0]}, petsc_args{argv[0]};
    bool petsc_part = false;
    for (int i = 1; i < argc; ++i) {
        if (!petsc_part && std::string(argv[i]) == "--") {
            petsc_part = true;
            continue;
        }
        (petsc_part ? petsc_args : catch_args).push_back(argv[i]);
    }
    int petsc_argc = static_cast<int>(petsc_args.size());
    petsc_args.push_back(nullptr);
    char** petsc_argv = petsc_args.data();

    int result = 0;
    {
        madcones::control::PetscSession petsc(petsc_argc, petsc_argv);
        PetscLogDefaultBegin();  // event counts let the tests check symbolic-factorisation reuse
        const int rank = madcones::control::PetscSession::rank();
        const std::string name = std::filesystem::path(argv[0]).filename().string();

        Catch::Session session;
        result = session.applyCommandLine(static_cast<int>(catch_args.size()), catch_args.data());
        if (result == 0) {
            std::filesystem::path log;
            if (rank != 0) {
                log = std::filesystem::temp_directory_path() /
                      (name + ".rank" + std::to_string(rank) + "." + std::to_string(::getpid()) + ".log");
                session.configData().outputFilename = log.string();
            }
            result = session.run();
            if (rank != 0) {
                if (result != 0) {
                    std::ifstream in(log);
                    std::string line;
                    while (std::getline(in, line)) std::cerr << "[rank " << rank << "] " << line << '\n';
                }
                std::error_code ignored;
                std::filesystem::remove(log, ignored);
            }
        }
        int worst = 0;
        MPI_Allreduce(&result, &worst, 1, MPI_INT, MPI_MAX, PETSC_COMM_WORLD);
        if (rank == 0 && worst != result)
            std::cerr << name << ": tests failed on other ranks (their reports are prefixed [rank N])\n";
        result = worst;
    }  // PETSc (and MPI) finalised here
    return result;
}
