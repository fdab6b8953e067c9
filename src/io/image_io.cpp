// EXR output through Imf::OutputFile with FLOAT slices (no half-float Rgba path, so values
// round-trip exactly) and PNG previews through libpng's simplified API.
#include "io/image_io.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <png.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <string>
#include <system_error>

#include "core/error.h"

namespace vmls {
namespace {

void checkImage(const std::filesystem::path& path, const Image& image) {
    if (image.width == 0 || image.height == 0)
        fail("cannot write image '", path.string(), "': it is empty (", image.width, " x ",
             image.height, ")");
    if (image.pixels.size() != size_t(image.width) * image.height)
        fail("cannot write image '", path.string(), "': ", image.pixels.size(),
             " pixels for ", image.width, " x ", image.height);
}

void createParent(const std::filesystem::path& path) {
    const std::filesystem::path parent = path.parent_path();
    if (parent.empty()) return;
    std::error_code ec;
    std::filesystem::create_directories(parent, ec);
    if (ec)
        fail("cannot write '", path.string(), "': cannot create folder '", parent.string(),
             "': ", ec.message());
}

constexpr const char* kChannels[4] = {"R", "G", "B", "A"};

}  // namespace

void writeExr(const std::filesystem::path& path, const Image& image) {
    checkImage(path, image);
    createParent(path);
    try {
        Imf::Header header(int(image.width), int(image.height));
        for (const char* name : kChannels) header.channels().insert(name, Imf::Channel(Imf::FLOAT));
        Imf::OutputFile file(path.c_str(), header);
        Imf::FrameBuffer frame;
        // The cast drops const only for the Slice interface; OutputFile reads the pixels.
        char* base = const_cast<char*>(reinterpret_cast<const char*>(image.pixels.data()));
        for (size_t c = 0; c < 4; ++c)
            frame.insert(kChannels[c], Imf::Slice(Imf::FLOAT, base + c * sizeof(float),
                                                  sizeof(vec4), sizeof(vec4) * image.width));
        file.setFrameBuffer(frame);
        file.writePixels(int(image.height));
    } catch (const std::exception& e) {
        fail("cannot write EXR '", path.string(), "': ", e.what());
    }
}

Image readExr(const std::filesystem::path& path) {
    try {
        Imf::InputFile file(path.c_str());
        const Imath::Box2i window = file.header().dataWindow();
        const int64_t width = int64_t(window.max.x) - window.min.x + 1;
        const int64_t height = int64_t(window.max.y) - window.min.y + 1;
        if (width <= 0 || height <= 0) fail("EXR '", path.string(), "' has an empty data window");
        const Imf::ChannelList& channels = file.header().channels();
        bool any = false;
        for (const char* name : kChannels) any = any || channels.findChannel(name) != nullptr;
        if (!any) fail("EXR '", path.string(), "' has none of the channels R, G, B, A");
        Image image;
        image.width = uint32_t(width);
        image.height = uint32_t(height);
        image.pixels.assign(size_t(width) * size_t(height), vec4(0.0f));
        Imf::FrameBuffer frame;
        for (size_t c = 0; c < 4; ++c)
            frame.insert(kChannels[c],
                         Imf::Slice::Make(Imf::FLOAT, &image.pixels[0][int(c)], window,
                                          sizeof(vec4), sizeof(vec4) * image.width, 1, 1,
                                          c == 3 ? 1.0 : 0.0));
        file.setFrameBuffer(frame);
        file.readPixels(window.min.y, window.max.y);
        return image;
    } catch (const Error&) {
        throw;
    } catch (const std::exception& e) {
        fail("cannot read EXR '", path.string(), "': ", e.what());
    }
}

namespace {

png_image pngHeader(uint32_t width, uint32_t height) {
    png_image png{};
    png.version = PNG_IMAGE_VERSION;
    png.width = width;
    png.height = height;
    png.format = PNG_FORMAT_RGB;
    return png;
}

void writePngRgb(const std::filesystem::path& path, uint32_t width, uint32_t height,
                 const std::vector<uint8_t>& rgb) {
    createParent(path);
    png_image png = pngHeader(width, height);
    if (!png_image_write_to_file(&png, path.c_str(), 0, rgb.data(), 0, nullptr)) {
        const std::string message = png.message;
        png_image_free(&png);
        fail("cannot write PNG '", path.string(), "': ", message);
    }
}

std::vector<uint8_t> previewRgb(const Image& image) {
    std::vector<uint8_t> rgb(image.pixels.size() * 3);
    for (size_t n = 0; n < image.pixels.size(); ++n)
        for (int c = 0; c < 3; ++c) rgb[3 * n + size_t(c)] = toByte(image.pixels[n][c]);
    return rgb;
}

}  // namespace

void writePng(const std::filesystem::path& path, const Image& image) {
    checkImage(path, image);
    writePngRgb(path, image.width, image.height, previewRgb(image));
}

std::vector<uint8_t> encodePng(const Image& image) {
    checkImage("the image", image);
    const std::vector<uint8_t> rgb = previewRgb(image);
    png_image png = pngHeader(image.width, image.height);
    png_alloc_size_t size = 0;
    // The first call measures, the second writes.
    if (png_image_write_to_memory(&png, nullptr, &size, 0, rgb.data(), 0, nullptr)) {
        std::vector<uint8_t> bytes(size);
        if (png_image_write_to_memory(&png, bytes.data(), &size, 0, rgb.data(), 0, nullptr)) {
            bytes.resize(size);
            return bytes;
        }
    }
    const std::string message = png.message;
    png_image_free(&png);
    fail("cannot encode a PNG: ", message);
}

void writePngRgba8(const std::filesystem::path& path, uint32_t width, uint32_t height,
                   const std::vector<uint8_t>& rgba) {
    if (width == 0 || height == 0 || rgba.size() != size_t(width) * height * 4)
        fail("cannot write PNG '", path.string(), "': ", rgba.size(), " bytes for a ", width, "x",
             height, " RGBA image");
    std::vector<uint8_t> rgb(size_t(width) * height * 3);
    for (size_t n = 0; n < size_t(width) * height; ++n)
        for (size_t c = 0; c < 3; ++c) rgb[3 * n + c] = rgba[4 * n + c];
    writePngRgb(path, width, height, rgb);
}

}  // namespace vmls
