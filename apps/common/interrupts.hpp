#pragma once
// Interrupts (SIGINT from Ctrl-C, SIGTERM) while result files are written.
//
// During a solve the default action ends the process, and nothing has been written yet. Once
// files are being staged (io::OutputSet), an interrupt must still leave no output behind: an
// InterruptWatch records the signal instead, the writer checks between steps and throws
// Interrupted, OutputSet's destructor removes the staged files, and main() ends the process
// with the signal's own status (130 for SIGINT, 143 for SIGTERM in a shell).
//
// Helper programs (the picture renderer) run through run_helper, not std::system: system()
// ignores SIGINT in the caller while the child runs, so a Ctrl-C that killed the renderer
// looked like a failed rendering and the results were committed anyway.
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <fcntl.h>
#include <stdexcept>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace madcones::app {

struct Interrupted : std::runtime_error {
    explicit Interrupted(int signal_number)
        : std::runtime_error(signal_number == SIGINT ? "interrupted (SIGINT)" : "terminated (SIGTERM)"), signal(signal_number) {}
    int signal;
};

namespace detail {
inline volatile std::sig_atomic_t pending_signal = 0;
inline void record_signal(int s) { pending_signal = s; }
}  // namespace detail

class InterruptWatch {
public:
    InterruptWatch() {
        struct sigaction a {};
        a.sa_handler = detail::record_signal;
        sigemptyset(&a.sa_mask);
        sigaction(SIGINT, &a, &old_int_);
        sigaction(SIGTERM, &a, &old_term_);
    }
    ~InterruptWatch() {
        sigaction(SIGINT, &old_int_, nullptr);
        sigaction(SIGTERM, &old_term_, nullptr);
    }
    InterruptWatch(const InterruptWatch&) = delete;
    InterruptWatch& operator=(const InterruptWatch&) = delete;

    static int pending() { return detail::pending_signal; }
    // Throws Interrupted if a signal arrived since the watch began.
    static void check() {
        if (const int s = pending()) throw Interrupted(s);
    }

private:
    struct sigaction old_int_ {}, old_term_ {};
};

// Runs `argv` (argv[0] a path) with stdout discarded and waits for it. Returns its exit status,
// or −1 if it could not be started or died of a signal other than an interrupt. A SIGINT or
// SIGTERM that reaches the child (Ctrl-C reaches the whole process group) or this process
// (under an InterruptWatch) ends the child and throws Interrupted.
inline int run_helper(const std::vector<std::string>& argv) {
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    const pid_t child = ::fork();
    if (child < 0) return -1;
    if (child == 0) {
        const int null = ::open("/dev/null", O_WRONLY);
        if (null >= 0) ::dup2(null, STDOUT_FILENO);
        std::signal(SIGINT, SIG_DFL);
        std::signal(SIGTERM, SIG_DFL);
        ::execv(args[0], args.data());
        ::_exit(127);
    }
    int status = 0;
    for (;;) {
        const pid_t r = ::waitpid(child, &status, 0);
        if (r == child) break;
        if (r < 0 && errno != EINTR) return -1;
        if (const int s = InterruptWatch::pending()) {  // this process was interrupted: end the child too
            ::kill(child, SIGTERM);
            ::waitpid(child, &status, 0);
            throw Interrupted(s);
        }
    }
    if (WIFSIGNALED(status)) {
        const int s = WTERMSIG(status);
        if (s == SIGINT || s == SIGTERM) throw Interrupted(s);
        return -1;
    }
    InterruptWatch::check();
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Ends the process as the signal would have (the status a shell reports as 128 + signal).
[[noreturn]] inline void exit_by_signal(int signal_number) {
    std::signal(signal_number, SIG_DFL);
    std::raise(signal_number);
    std::_Exit(128 + signal_number);
}

}  // namespace madcones::app
