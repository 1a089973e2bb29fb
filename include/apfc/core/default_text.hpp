// A component's default value as the text a parameter table shows and the loader parses, so that
// the value is written once, in the component's struct, and the table (ParamSpec::fallback, the
// generated docs/scenario-reference.md, and the loader's fallback) reads it from there.
#pragma once

namespace apfc {

// The shortest decimal text that reads back as v exactly ("0.001", "1e-09", "20"). The text lives
// for the process (tables are built once), so the pointer may be stored in a ParamSpec.
const char* defaultText(double v);
// An integer key's default ("20000000"), for the same use.
const char* defaultText(long v);
inline const char* defaultText(int v) { return defaultText(static_cast<long>(v)); }

}  // namespace apfc
