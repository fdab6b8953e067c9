// A scene edited in the window: checked by the scene reader before it is built, and saved as a
// scene file that vmls render reads.
#pragma once

#include <filesystem>

#include "base/scene.h"

namespace vmls {

/// `edited` as the reader checks a file: through the text it would be saved as, so that every
/// value and cross-key rule is checked by the same code with the same messages (which name the
/// scene file "(as edited)" and the lines of the saved text). File and camera stay as they are.
/// Throws Error for a value a scene file cannot hold.
Scene checkedEdit(const Scene& edited);

/// Writes the scene as TOML (io/scene_file.h's saveScene); throws Error naming the path.
void saveEditedScene(const std::filesystem::path& path, const Scene& scene);

}  // namespace vmls
