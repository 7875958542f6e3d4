#pragma once
// Running another program through the shell: the git commit of a run, the Figure 6 plot.
// popen is enough here (short commands, output read whole); one helper so that quoting and exit
// codes are handled in one place.

#include <string>

namespace modelseg {

struct CommandResult {
  int exit_code = -1;  ///< the command's exit status; -1 when it could not run or was killed
  std::string output;  ///< its standard output (and standard error with merge_stderr)
};

/// Runs `command` with /bin/sh and waits for it. Standard error is merged into `output` when
/// `merge_stderr`, else discarded.
CommandResult run_command(const std::string& command, bool merge_stderr = false);

/// `text` as one shell word: single-quoted, embedded single quotes escaped.
std::string shell_quote(const std::string& text);

}  // namespace modelseg
