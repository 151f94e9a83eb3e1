#pragma once
// The one check of a name read from a file (a table id, a test, training, feature-set, layout, zone or scene
// name) before it becomes part of a path: such names are plain identifiers, so none can leave the output
// folder ('../x', '/abs'), hide a file or collide with the '.NAME.tmp.HOST.PID.N' temporaries of
// core/atomic_file.h. Every loader calls it and refuses the file at the name's line.
#include <cstddef>
#include <string>
#include <string_view>

namespace uwb::core {

// The longest name IsPlainName accepts: room for the prefixes and suffixes a name is given on disk.
inline constexpr size_t kMaxPlainNameLength = 128;

// Whether `name` is 1..kMaxPlainNameLength characters of A-Z a-z 0-9 _ - ., not starting with '.'.
bool IsPlainName(std::string_view name);

// "" when IsPlainName(name), else what a loader's error says: "expected a plain name (letters, digits, '_',
// '-' and '.', not starting with '.', at most 128 characters; it names files), got '../x'".
std::string PlainNameProblem(std::string_view name);

}  // namespace uwb::core
