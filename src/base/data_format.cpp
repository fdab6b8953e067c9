// The extension table of data_format.h.
#include "base/data_format.h"

#include <algorithm>
#include <array>
#include <string_view>
#include <utility>

namespace vmls {
namespace {

constexpr std::array<std::pair<std::string_view, DataFormat>, 13> kExtensions{{
    {".vtk", DataFormat::LegacyVtk},
    {".vti", DataFormat::VtkXml},
    {".vts", DataFormat::VtkXml},
    {".vtr", DataFormat::VtkXml},
    {".vtu", DataFormat::VtkXml},
    {".vtp", DataFormat::VtkXml},
    {".nrrd", DataFormat::Nrrd},
    {".nhdr", DataFormat::Nrrd},
    {".node", DataFormat::TetGen},
    {".ele", DataFormat::TetGen},
    {".xyzf", DataFormat::PointTable},
    {".txt", DataFormat::PointTable},
    {".raw", DataFormat::Raw},
}};

}  // namespace

std::optional<DataFormat> dataFormatOf(const std::filesystem::path& file) {
    std::string ext = file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    for (const auto& [e, format] : kExtensions)
        if (ext == e) return format;
    return std::nullopt;
}

VolumeSource sourceOf(DataFormat format) {
    return format == DataFormat::Raw ? VolumeSource::Raw : VolumeSource::Mesh;
}

std::string knownDataExtensions() {
    std::string list;
    for (const auto& [e, format] : kExtensions) list += (list.empty() ? "" : ", ") + std::string(e.substr(1));
    return list;
}

}  // namespace vmls
