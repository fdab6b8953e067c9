// libFuzzer target: the NRRD reader. The input is a header with attached data, or, when it holds
// "\n#data#\n", a detached header (before) and its data file (after), which the header names as
// "@DATA@" (replaced by the file's real name, which holds the process id).
#include <string>

#include "fuzz_input.h"
#include "volume/nrrd.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace vmls;
    const auto parts = fuzz::split(data, size, "\n#data#\n");
    const std::string dataName = fuzz::asFile(parts.second, "d.raw").filename().string();
    std::string text(parts.first);
    for (size_t at = text.find("@DATA@"); at != std::string::npos; at = text.find("@DATA@", at + dataName.size()))
        text.replace(at, 6, dataName);
    const auto header = fuzz::asFile(text, parts.second.empty() ? "v.nrrd" : "v.nhdr");
    fuzz::expectCleanRefusal([&] { readNrrd(header); });
    return 0;
}
