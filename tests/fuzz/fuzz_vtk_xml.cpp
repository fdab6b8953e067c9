// libFuzzer target: the VTK XML reader (.vti .vts .vtr .vtu .vtp) and, for a mesh, the boundary
// of what it read. The first input byte picks the extension, which names the file in messages
// only: the reader follows the document's own type.
#include "fuzz_input.h"
#include "mesh/tet_mesh.h"
#include "mesh/vtk_xml.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace vmls;
    if (size < 1) return 0;
    static const char* const kNames[] = {"x.vti", "x.vts", "x.vtr", "x.vtu", "x.vtp"};
    const char* name = kNames[data[0] % 5];
    ++data;
    --size;
    fuzz::expectCleanRefusal([&] {
        VtkDataset d = readVtkXml(fuzz::asFile({reinterpret_cast<const char*>(data), size}, name));
        if (!d.mesh.scattered()) boundaryFaces(d.mesh);
    });
    return 0;
}
