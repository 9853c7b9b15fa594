// SIGINT and SIGTERM as a request to stop: the handler only records the signal, the run
// loop polls it (RunControl::stop), finishes its step, writes its checkpoint and returns
// exit code 130.  The command line installs the handlers for the whole process before it
// loads anything, so a signal while loading, or a burst of them, never ends the process
// by the signal.
#pragma once

#include <csignal>

namespace augur::app {

void install_stop_signals();   // for the rest of the process (idempotent)
bool stop_requested();         // a SIGINT or SIGTERM arrived since the start
int stop_signal();             // which (0: none)

// Installs the handlers for its lifetime and restores the previous ones after (in-process
// callers of the command-line shells, such as tests); the request is never cleared.
class StopSignalScope {
 public:
  StopSignalScope();
  ~StopSignalScope();
  StopSignalScope(const StopSignalScope&) = delete;
  StopSignalScope& operator=(const StopSignalScope&) = delete;

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

}  // namespace augur::app
