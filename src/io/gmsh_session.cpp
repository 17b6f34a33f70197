#include "io/gmsh_session.hpp"

#include <exception>
#include <vector>

#include <gmsh.h>

#include "io/mesh_error.hpp"

namespace madcones::io {

GmshSession& GmshSession::get() {
    // A function-local static is created after libgmsh's own statics and destroyed
    // before them, so finalize() at exit runs while Gmsh is still intact.
    static GmshSession session;
    return session;
}

GmshSession::GmshSession() {
    gmsh::initialize(0, nullptr, false);
    gmsh::option::setNumber("General.Terminal", 0);
    gmsh::option::setNumber("General.AbortOnError", 0);
}

GmshSession::~GmshSession() { gmsh::finalize(); }

void GmshSession::run(const std::string& source, const std::function<void()>& operation) {
    gmsh::clear();
    gmsh::logger::start();
    std::string thrown;
    try {
        operation();
    } catch (const MeshInputError&) {  // already says what is wrong
        gmsh::logger::stop();
        gmsh::clear();
        throw;
    } catch (const std::string& message) {  // how Gmsh 4.8 throws
        thrown = message;
    } catch (const std::exception& e) {
        thrown = e.what();
    }
    std::vector<std::string> log;
    gmsh::logger::get(log);
    gmsh::logger::stop();  // also discards the log, so the next run starts empty
    std::string first_error;
    for (const std::string& line : log)
        if (line.rfind("Error: ", 0) == 0) {
            first_error = line.substr(7);
            break;
        }
    if (first_error.empty()) first_error = thrown;
    if (!first_error.empty()) {
        gmsh::clear();
        throw MeshInputError(source, "Gmsh: " + first_error);
    }
}

}  // namespace madcones::io
