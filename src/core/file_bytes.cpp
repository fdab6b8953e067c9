// readFileBytes: one whole-file read for the readers.
#include "core/file_bytes.h"

#include <fstream>
#include <sstream>
#include <system_error>

#include "core/error.h"

namespace vmls {

std::string readFileBytes(const std::filesystem::path& file, std::string_view kind) {
    std::error_code ec;
    if (std::filesystem::is_directory(file, ec))
        fail(file.string(), ": is a directory, not a ", kind);
    std::ifstream in(file, std::ios::binary);
    if (!in) fail("cannot open ", kind, " ", file.string());
    std::ostringstream s;
    s << in.rdbuf();
    if (in.bad()) fail(file.string(), ": read error");
    return s.str();
}

}  // namespace vmls
