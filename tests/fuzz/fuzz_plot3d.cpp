// libFuzzer target: the PLOT3D reader (an xyz grid and its q file, cut at a separator) and the
// tetrahedralization of what it reads.
#include "fuzz_input.h"
#include "mesh/curvilinear.h"
#include "mesh/plot3d.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace vmls;
    const auto parts = fuzz::split(data, size, "#q-file#");
    const std::string_view xyz = parts.first, q = parts.second;
    fuzz::expectCleanRefusal([&] {
        const CurvilinearGrid grid =
            readPlot3d(fuzz::asFile(xyz, "g.xyz"), fuzz::asFile(q, "g.q"), "density");
        tetrahedralize(grid);
    });
    return 0;
}
