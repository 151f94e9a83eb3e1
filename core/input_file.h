#pragma once
// Checks on a path given as an input file, before it is opened.
#include <string>

namespace uwb::core {

// Throws InputError("<path>: is a directory, expected a file") when `path` names a directory (opening one
// for reading succeeds, and the read then looks like an empty file). Does nothing otherwise.
void ThrowIfDirectory(const std::string& path);

}  // namespace uwb::core
