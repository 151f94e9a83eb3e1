#pragma once
// Finding a helper program (ffmpeg, ffprobe, gnuplot) the way a POSIX shell would, without running one.
#include <string>

namespace uwb::core {

// Sets *path to the full path of the executable `name` and returns true:
//  - when `name` contains a '/', it is taken as a path and accepted as is if it is an executable file;
//  - otherwise the directories of $PATH are searched in order (an empty entry means "."; "/usr/bin:/bin"
//    when PATH is unset) for an executable file `<dir>/name`.
// Returns false, leaving *path unchanged, when there is none or `name` is empty. Directories never match.
// Reads the environment; does not throw.
bool FindExecutable(const std::string& name, std::string* path);

}  // namespace uwb::core
