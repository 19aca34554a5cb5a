#pragma once

// Image paths from the command line: each argument a directory (its image files, in natural
// order), a file, or a glob pattern. An argument that names nothing is a usage error, printed
// with the argument.

#include <string>
#include <vector>

namespace cyclops::tools {

bool ExpandImagePaths(const std::vector<std::string>& args, std::vector<std::string>& paths);

}  // namespace cyclops::tools
