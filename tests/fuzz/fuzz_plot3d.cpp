// libFuzzer target: the PLOT3D reader (an xyz grid and its q file, cut at a separator; one block
// or several) and the tetrahedralization of what it reads, every block together, then the last
// block of a multi-block file read alone.
#include "fuzz_input.h"
#include "mesh/curvilinear.h"
#include "mesh/plot3d.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace vmls;
    const auto parts = fuzz::split(data, size, "#q-file#");
    const std::string_view xyz = parts.first, q = parts.second;
    fuzz::expectCleanRefusal([&] {
        const auto xyzFile = fuzz::asFile(xyz, "g.xyz");
        const auto qFile = fuzz::asFile(q, "g.q");
        const CurvilinearGrid grid = readPlot3d(xyzFile, qFile, "density");
        const uint32_t blocks = grid.fileBlocks;
        tetrahedralize(grid);
        if (blocks > 1) readPlot3d(xyzFile, qFile, "pressure", blocks);
    });
    return 0;
}
