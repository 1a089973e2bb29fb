// Where apfc finds its data (figure scripts, scenarios, models) at run time: PREFIX/share/apfc
// beside the running binary PREFIX/bin/apfc (found through /proc/self/exe, so an installed or
// unpacked tree works wherever it is), then the source tree the binary was built from.
#pragma once

#include <string>
#include <vector>

namespace apfc::cli {

// The directories searched, in order: $APFC_DATA_DIR (if set), the binary's share/apfc, the
// source tree's apps/apfc (scripts) and the source root (scenarios/, models/).
std::vector<std::string> dataDirs();

// The first existing DIR/rel over dataDirs(); "" if none.
std::string findDataFile(const std::string& rel);

// The searched directories joined for a message: "A, B and C".
std::string dataDirsText();

}  // namespace apfc::cli
