// libFuzzer target: the raw volume reader. The first 5 bytes choose dims (1..16 per axis), dtype
// and byte order; the rest is the file.
#include "base/volume_params.h"
#include "fuzz_input.h"
#include "volume/raw_volume.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace vmls;
    if (size < 5) return 0;
    VolumeParams desc;
    desc.source = VolumeSource::Raw;
    desc.dims = uvec3(1u + data[0] % 16u, 1u + data[1] % 16u, 1u + data[2] % 16u);
    desc.dtype = DType(data[3] % 4u);
    desc.bigEndian = data[4] & 1u;
    desc.headerBytes = (data[4] >> 1) % 8u;
    desc.file = fuzz::asFile({reinterpret_cast<const char*>(data + 5), size - 5}, "v.raw");
    fuzz::expectCleanRefusal([&] { readRawVolume(desc, "fuzz.toml"); });
    return 0;
}
