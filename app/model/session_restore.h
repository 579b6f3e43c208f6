// Session restore: what `tangible` opens when it is started without a file. The last project or character
// opened (File > Recent's first entry: a project once it was saved, so its plan comes back) when it still
// exists, otherwise the demo character.
#pragma once

#include <string>
#include <vector>

namespace tangible::app {

// `requested`: the file named on the command line ("" : none); `recent`: File > Recent, newest first;
// `demo`: the bundled demo character. Returns the file to open.
std::string startup_file(const std::string& requested, const std::vector<std::string>& recent,
                         const std::string& demo);

}  // namespace tangible::app
