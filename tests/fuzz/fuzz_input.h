// What the fuzz targets share: the input as a file (the readers take paths), split into parts for
// readers of two files, and the rule that a reader may refuse input only with vmls::Error.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"

namespace vmls::fuzz {

/// `bytes` written to a file of this process named `name` (in /dev/shm when it exists, so that
/// a million runs do not wear a disk).
inline std::filesystem::path asFile(std::string_view bytes, const std::string& name) {
    static const std::filesystem::path dir =
        std::filesystem::exists("/dev/shm") ? "/dev/shm" : std::filesystem::temp_directory_path();
    const std::filesystem::path path = dir / ("vmls_fuzz_" + std::to_string(getpid()) + "_" + name);
    std::ofstream(path, std::ios::binary | std::ios::trunc)
        .write(bytes.data(), std::streamsize(bytes.size()));
    return path;
}

/// The input cut at the first occurrence of `separator` (the second part empty without one): one
/// input for readers of two files (PLOT3D xyz and q, TetGen .node and .ele).
inline std::pair<std::string_view, std::string_view> split(const uint8_t* data, size_t size,
                                                           std::string_view separator) {
    const std::string_view all(reinterpret_cast<const char*>(data), size);
    const size_t at = all.find(separator);
    if (at == std::string_view::npos) return {all, {}};
    return {all.substr(0, at), all.substr(at + separator.size())};
}

/// Runs `read`; a vmls::Error (a clear message for bad input) is the expected way to refuse.
/// Anything else escapes, and libFuzzer reports it as a crash.
template <class F>
void expectCleanRefusal(F&& read) {
    try {
        read();
    } catch (const Error&) {
    }
}

}  // namespace vmls::fuzz
