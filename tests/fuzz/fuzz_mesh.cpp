// libFuzzer target: the mesh readers (legacy VTK, TetGen .node/.ele, scattered x y z f) and the
// validation and boundary of what they read. The first input byte picks the reader.
#include "fuzz_input.h"
#include "mesh/mesh_io.h"
#include "mesh/tet_mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace vmls;
    if (size < 1) return 0;
    const uint8_t pick = data[0] % 3;
    ++data;
    --size;
    fuzz::expectCleanRefusal([&] {
        TetMesh mesh;
        if (pick == 0) {
            mesh = readMesh(fuzz::asFile({reinterpret_cast<const char*>(data), size}, "m.vtk"));
        } else if (pick == 1) {
            const auto parts = fuzz::split(data, size, "\n#ele\n");
            fuzz::asFile(parts.first, "m.node");
            mesh = readMesh(fuzz::asFile(parts.second, "m.ele"));
        } else {
            mesh = readMesh(fuzz::asFile({reinterpret_cast<const char*>(data), size}, "m.xyzf"));
        }
        if (!mesh.scattered()) boundaryFaces(mesh);
    });
    return 0;
}
