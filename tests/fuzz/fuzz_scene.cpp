// libFuzzer target: the scene-file reader, and its writer's promise that what it writes reads back
// into the same text (a scene that parses but does not round-trip is a bug).
#include <cstdlib>
#include <string>

#include "fuzz_input.h"
#include "io/scene_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace vmls;
    const std::string text(reinterpret_cast<const char*>(data), size);
    Scene scene;
    try {
        scene = parseScene(text, "/fuzz/scene.toml");
    } catch (const Error&) {
        return 0;
    }
    sceneSettingsText(scene);
    std::string written;
    try {
        written = sceneToToml(scene);
    } catch (const Error&) {
        return 0;  // a value no scene file can hold (NaN, infinity): refused by name
    }
    const Scene again = parseScene(written, "/fuzz/scene.toml");
    if (sceneToToml(again) != written) std::abort();
    return 0;
}
