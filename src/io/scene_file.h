// Scene files (TOML): the reader checks every key for type, length and range, and names the file,
// the line and the key in every message; the writer is its inverse. scenes/README.md documents
// every key.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "base/scene.h"

namespace vmls {

/// Reads and validates a scene file; throws Error naming the file (and line and key) on any problem.
/// overrides are "table.key=value" strings (vmls --set) applied on top of the file.
Scene loadScene(const std::filesystem::path& path, const std::vector<std::string>& overrides = {});

/// Parses scene text; `path` is used for messages and to resolve relative paths.
Scene parseScene(std::string_view text, const std::filesystem::path& path,
                 const std::vector<std::string>& overrides = {});

/// Checks one "table.key=value" as --set would on a default scene, with messages that name
/// `origin` where --set's name the option ("vmls.Grid: [volume] spacing = -1 must be > 0").
void checkSceneValue(const std::string& origin, const std::string& assignment);

/// The scene as TOML text that parseScene reads back into an equal Scene (scene_writer.cpp): every
/// table and key in the reader's spelling, optional values only when set, paths absolute, numbers
/// in their shortest exact form. Throws Error naming the key for a value no scene file can hold
/// (NaN, infinity).
std::string sceneToToml(const Scene& scene);

/// Every section's keys with their values in scene-file syntax, one line per table (and per
/// element of an array of tables: "[camera] eye = [...], up = [0.0, 0.0, 1.0], fov = 30.0, ..."),
/// for vmls info. Keys left unset show their meaning in parentheses ("table_step = (the longest
/// table length)"), empty arrays of tables as [], irregular data the support they use; keys the
/// volume's source does not use are left out. Never throws: NaN and infinities read nan and inf.
std::string sceneSettingsText(const Scene& scene);

/// Writes sceneToToml(scene) to `path`; throws Error naming the path when it cannot be written.
void saveScene(const std::filesystem::path& path, const Scene& scene);

}  // namespace vmls
