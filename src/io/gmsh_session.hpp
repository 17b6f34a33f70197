#pragma once
// Gmsh is a process-wide library: one initialize() per process, one current model, and
// its own message log. This wrapper initializes it once, quietly, and runs each Gmsh
// operation with the log captured so that Gmsh's error text ends up in a MeshInputError
// instead of on the terminal. Not thread-safe (neither is Gmsh).
#include <functional>
#include <string>

namespace madcones::io {

class GmshSession {
public:
    // The session, initialized on first use: initialize(0, 0, false) (no config files),
    // General.Terminal = 0 (silent) and General.AbortOnError = 0 -- see run().
    static GmshSession& get();

    // Runs `operation` on a cleared model and leaves the resulting model for the caller
    // to read (and gmsh::clear()). If Gmsh logs an error or throws, clears the model and
    // throws MeshInputError(source, "Gmsh: <first error>"); a MeshInputError thrown by
    // `operation` itself passes through unchanged.
    //
    // Why AbortOnError = 0: with the API default (2) Gmsh 4.8 throws from inside
    // gmsh::open and leaves its "busy" flag set, after which every later open is silently
    // ignored ("I'm busy! Ask me that later"). Logged errors are checked instead.
    void run(const std::string& source, const std::function<void()>& operation);

    GmshSession(const GmshSession&) = delete;
    GmshSession& operator=(const GmshSession&) = delete;

private:
    GmshSession();
    ~GmshSession();
};

}  // namespace madcones::io
