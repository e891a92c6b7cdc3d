// The command line of a subcommand: its flags, checked before it runs.
#ifndef BIS_TOOLS_FLAGS_H_
#define BIS_TOOLS_FLAGS_H_

#include <gflags/gflags.h>

#include <string>
#include <vector>

#include "command.h"

namespace bis::tools {

/// Whether `flag` is one of `command`'s (defined in its source file or one
/// of its shared flags).
bool flag_belongs(const gflags::CommandLineFlagInfo& flag,
                  const Command& command);

/// Sets `command`'s flags from `args` (the words after the command's name)
/// and returns the other words in `positional`. Accepts --name=value,
/// --name value, --name and --noname for booleans, and the same with one
/// dash (gflags' forms); everything after "--" is positional. A flag that
/// is not the command's, in any form, a missing or unparsable value and a
/// number outside its range (--jobs, --resamples, --splits,
/// --episode_timeout) print one line naming the flag and what was expected
/// and return false (the caller exits 2).
bool parse_command_flags(const Command& command,
                         const std::vector<std::string>& args,
                         std::vector<std::string>* positional);

}  // namespace bis::tools

#endif  // BIS_TOOLS_FLAGS_H_
