// Edits through the scene file's reader and writer.
#include "scene/scene_edit.h"

#include "io/scene_file.h"

namespace vmls {

Scene checkedEdit(const Scene& edited) {
    Scene s = parseScene(sceneToToml(edited), edited.file.string() + " (as edited)");
    s.file = edited.file;
    s.camera = edited.camera;
    return s;
}

void saveEditedScene(const std::filesystem::path& path, const Scene& scene) {
    saveScene(path, scene);
}

}  // namespace vmls
