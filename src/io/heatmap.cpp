// Heat maps drawn into an 8-bit RGB canvas with a built-in 5 x 7 bitmap font (no font library),
// written through libpng's simplified API, which reports errors by return value, not longjmp.
#include "io/heatmap.h"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string_view>
#include <system_error>

#include "core/error.h"

namespace vmls {
namespace {

/// One glyph of the font: 7 rows of 5 columns, '#' set.
struct Glyph {
    char c;
    const char* rows[7];
};

// Lower-case letters with descenders sit one row higher, as on HD44780 character displays.
constexpr Glyph kFont[] = {
    {' ', {".....", ".....", ".....", ".....", ".....", ".....", "....."}},
    {'0', {".###.", "#...#", "#..##", "#.#.#", "##..#", "#...#", ".###."}},
    {'1', {"..#..", ".##..", "..#..", "..#..", "..#..", "..#..", ".###."}},
    {'2', {".###.", "#...#", "....#", "...#.", "..#..", ".#...", "#####"}},
    {'3', {"#####", "...#.", "..#..", "...#.", "....#", "#...#", ".###."}},
    {'4', {"...#.", "..##.", ".#.#.", "#..#.", "#####", "...#.", "...#."}},
    {'5', {"#####", "#....", "####.", "....#", "....#", "#...#", ".###."}},
    {'6', {"..##.", ".#...", "#....", "####.", "#...#", "#...#", ".###."}},
    {'7', {"#####", "....#", "...#.", "..#..", ".#...", ".#...", ".#..."}},
    {'8', {".###.", "#...#", "#...#", ".###.", "#...#", "#...#", ".###."}},
    {'9', {".###.", "#...#", "#...#", ".####", "....#", "...#.", ".##.."}},
    {'A', {".###.", "#...#", "#...#", "#...#", "#####", "#...#", "#...#"}},
    {'B', {"####.", "#...#", "#...#", "####.", "#...#", "#...#", "####."}},
    {'C', {".###.", "#...#", "#....", "#....", "#....", "#...#", ".###."}},
    {'D', {"###..", "#..#.", "#...#", "#...#", "#...#", "#..#.", "###.."}},
    {'E', {"#####", "#....", "#....", "####.", "#....", "#....", "#####"}},
    {'F', {"#####", "#....", "#....", "####.", "#....", "#....", "#...."}},
    {'G', {".###.", "#...#", "#....", "#.###", "#...#", "#...#", ".####"}},
    {'H', {"#...#", "#...#", "#...#", "#####", "#...#", "#...#", "#...#"}},
    {'I', {".###.", "..#..", "..#..", "..#..", "..#..", "..#..", ".###."}},
    {'J', {"..###", "...#.", "...#.", "...#.", "...#.", "#..#.", ".##.."}},
    {'K', {"#...#", "#..#.", "#.#..", "##...", "#.#..", "#..#.", "#...#"}},
    {'L', {"#....", "#....", "#....", "#....", "#....", "#....", "#####"}},
    {'M', {"#...#", "##.##", "#.#.#", "#.#.#", "#...#", "#...#", "#...#"}},
    {'N', {"#...#", "#...#", "##..#", "#.#.#", "#..##", "#...#", "#...#"}},
    {'O', {".###.", "#...#", "#...#", "#...#", "#...#", "#...#", ".###."}},
    {'P', {"####.", "#...#", "#...#", "####.", "#....", "#....", "#...."}},
    {'Q', {".###.", "#...#", "#...#", "#...#", "#.#.#", "#..#.", ".##.#"}},
    {'R', {"####.", "#...#", "#...#", "####.", "#.#..", "#..#.", "#...#"}},
    {'S', {".####", "#....", "#....", ".###.", "....#", "....#", "####."}},
    {'T', {"#####", "..#..", "..#..", "..#..", "..#..", "..#..", "..#.."}},
    {'U', {"#...#", "#...#", "#...#", "#...#", "#...#", "#...#", ".###."}},
    {'V', {"#...#", "#...#", "#...#", "#...#", "#...#", ".#.#.", "..#.."}},
    {'W', {"#...#", "#...#", "#...#", "#.#.#", "#.#.#", "#.#.#", ".#.#."}},
    {'X', {"#...#", "#...#", ".#.#.", "..#..", ".#.#.", "#...#", "#...#"}},
    {'Y', {"#...#", "#...#", "#...#", ".#.#.", "..#..", "..#..", "..#.."}},
    {'Z', {"#####", "....#", "...#.", "..#..", ".#...", "#....", "#####"}},
    {'a', {".....", ".....", ".###.", "....#", ".####", "#...#", ".####"}},
    {'b', {"#....", "#....", "#.##.", "##..#", "#...#", "#...#", "####."}},
    {'c', {".....", ".....", ".###.", "#....", "#....", "#...#", ".###."}},
    {'d', {"....#", "....#", ".##.#", "#..##", "#...#", "#...#", ".####"}},
    {'e', {".....", ".....", ".###.", "#...#", "#####", "#....", ".###."}},
    {'f', {"..##.", ".#..#", ".#...", "###..", ".#...", ".#...", ".#..."}},
    {'g', {".....", ".####", "#...#", "#...#", ".####", "....#", ".###."}},
    {'h', {"#....", "#....", "#.##.", "##..#", "#...#", "#...#", "#...#"}},
    {'i', {"..#..", ".....", ".##..", "..#..", "..#..", "..#..", ".###."}},
    {'j', {"...#.", ".....", "..##.", "...#.", "...#.", "#..#.", ".##.."}},
    {'k', {"#....", "#....", "#..#.", "#.#..", "##...", "#.#..", "#..#."}},
    {'l', {".##..", "..#..", "..#..", "..#..", "..#..", "..#..", ".###."}},
    {'m', {".....", ".....", "##.#.", "#.#.#", "#.#.#", "#...#", "#...#"}},
    {'n', {".....", ".....", "#.##.", "##..#", "#...#", "#...#", "#...#"}},
    {'o', {".....", ".....", ".###.", "#...#", "#...#", "#...#", ".###."}},
    {'p', {".....", ".....", "####.", "#...#", "####.", "#....", "#...."}},
    {'q', {".....", ".....", ".##.#", "#..##", ".####", "....#", "....#"}},
    {'r', {".....", ".....", "#.##.", "##..#", "#....", "#....", "#...."}},
    {'s', {".....", ".....", ".###.", "#....", ".###.", "....#", "####."}},
    {'t', {".#...", ".#...", "###..", ".#...", ".#...", ".#..#", "..##."}},
    {'u', {".....", ".....", "#...#", "#...#", "#...#", "#..##", ".##.#"}},
    {'v', {".....", ".....", "#...#", "#...#", "#...#", ".#.#.", "..#.."}},
    {'w', {".....", ".....", "#...#", "#...#", "#.#.#", "#.#.#", ".#.#."}},
    {'x', {".....", ".....", "#...#", ".#.#.", "..#..", ".#.#.", "#...#"}},
    {'y', {".....", ".....", "#...#", "#...#", ".####", "....#", ".###."}},
    {'z', {".....", ".....", "#####", "...#.", "..#..", ".#...", "#####"}},
    {'.', {".....", ".....", ".....", ".....", ".....", ".##..", ".##.."}},
    {',', {".....", ".....", ".....", ".....", ".##..", "..#..", ".#..."}},
    {'/', {".....", "....#", "...#.", "..#..", ".#...", "#....", "....."}},
    {'-', {".....", ".....", ".....", "#####", ".....", ".....", "....."}},
    {'+', {".....", "..#..", "..#..", "#####", "..#..", "..#..", "....."}},
    {'=', {".....", ".....", "#####", ".....", "#####", ".....", "....."}},
    {'_', {".....", ".....", ".....", ".....", ".....", ".....", "#####"}},
    {':', {".....", ".##..", ".##..", ".....", ".##..", ".##..", "....."}},
    {'(', {"...#.", "..#..", ".#...", ".#...", ".#...", "..#..", "...#."}},
    {')', {".#...", "..#..", "...#.", "...#.", "...#.", "..#..", ".#..."}},
    {'%', {"##...", "##..#", "...#.", "..#..", ".#...", "#..##", "...##"}},
    {'?', {".###.", "#...#", "....#", "...#.", "..#..", ".....", "..#.."}},
};

constexpr int kGlyphWidth = 5;
constexpr int kGlyphHeight = 7;
constexpr int kGlyphAdvance = kGlyphWidth + 1;

const Glyph& glyphFor(char c) {
    const Glyph* unknown = nullptr;
    for (const Glyph& glyph : kFont) {
        if (glyph.c == c) return glyph;
        if (glyph.c == '?') unknown = &glyph;
    }
    return *unknown;
}

/// Width in canvas pixels of text drawn at the given font scale.
uint32_t textWidth(std::string_view text, uint32_t scale) {
    if (text.empty()) return 0;
    return uint32_t(text.size() * kGlyphAdvance - 1) * scale;
}

// matplotlib's viridis at entries 0, 16, ..., 240, 255 of its 256-entry table.
constexpr double kViridis[17][4] = {
    {0, 0.267004, 0.004874, 0.329415},   {16, 0.282327, 0.094955, 0.417331},
    {32, 0.278826, 0.175490, 0.483397},  {48, 0.258965, 0.251537, 0.524736},
    {64, 0.229739, 0.322361, 0.545706},  {80, 0.199430, 0.387607, 0.554642},
    {96, 0.172719, 0.448791, 0.557885},  {112, 0.149039, 0.508051, 0.557250},
    {128, 0.127568, 0.566949, 0.550556}, {144, 0.120638, 0.625828, 0.533488},
    {160, 0.157851, 0.683765, 0.501686}, {176, 0.246070, 0.738910, 0.452024},
    {192, 0.369214, 0.788888, 0.382914}, {208, 0.515992, 0.831158, 0.294279},
    {224, 0.678489, 0.863742, 0.189503}, {240, 0.845561, 0.887322, 0.099702},
    {255, 0.993248, 0.906157, 0.143936},
};

constexpr Rgb8 kBackground = {255, 255, 255};
constexpr Rgb8 kInk = {0, 0, 0};

/// An 8-bit RGB picture with clipped drawing.
class Canvas {
public:
    Canvas(uint32_t width, uint32_t height, Rgb8 fill)
        : m_width(width), m_height(height), m_rgb(size_t(width) * height * 3) {
        for (size_t n = 0; n < size_t(width) * height; ++n)
            std::copy(fill.begin(), fill.end(), m_rgb.begin() + std::ptrdiff_t(3 * n));
    }

    void fillRect(int64_t x, int64_t y, int64_t w, int64_t h, Rgb8 colour) {
        const int64_t x0 = std::max<int64_t>(x, 0), x1 = std::min<int64_t>(x + w, m_width);
        const int64_t y0 = std::max<int64_t>(y, 0), y1 = std::min<int64_t>(y + h, m_height);
        for (int64_t yy = y0; yy < y1; ++yy)
            for (int64_t xx = x0; xx < x1; ++xx) {
                const size_t n = 3 * (size_t(yy) * m_width + size_t(xx));
                std::copy(colour.begin(), colour.end(), m_rgb.begin() + std::ptrdiff_t(n));
            }
    }

    /// Draws text with its top-left corner at (x, y), each font pixel scale x scale.
    void drawText(int64_t x, int64_t y, std::string_view text, uint32_t scale, Rgb8 colour) {
        const int64_t s = scale;
        for (size_t i = 0; i < text.size(); ++i) {
            const Glyph& glyph = glyphFor(text[i]);
            const int64_t left = x + int64_t(i) * kGlyphAdvance * s;
            for (int row = 0; row < kGlyphHeight; ++row)
                for (int col = 0; col < kGlyphWidth; ++col)
                    if (glyph.rows[row][col] == '#')
                        fillRect(left + col * s, y + row * s, s, s, colour);
        }
    }

    const std::vector<uint8_t>& rgb() const { return m_rgb; }

private:
    uint32_t m_width;
    uint32_t m_height;
    std::vector<uint8_t> m_rgb;
};

/// A tick value as short text: integers plain, otherwise up to two decimals ("2.5", "0.75").
std::string formatTick(double value) {
    char text[64];
    std::snprintf(text, sizeof(text), "%.2f", value);
    std::string s = text;
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
    return s;
}

constexpr int kTicks = 5;  // 0, max and 3 between

/// Tick k of kTicks on [0, range]: evenly spaced, rounded to whole counts once range >= 20 (moves
/// a tick by under 2.5% of the bar); each tick is drawn at its value, so its label is exact.
double tickValue(int k, uint32_t range) {
    const double value = double(range) * k / (kTicks - 1);
    return range >= 20 ? std::round(value) : value;
}

/// The largest count the map spans: max(counts), or 1 when every count is 0.
uint32_t mapRange(uint32_t maxCount) { return std::max<uint32_t>(maxCount, 1); }

}  // namespace

Rgb8 heatmapColour(double t) {
    const double u = (std::isnan(t) ? 0.0 : std::clamp(t, 0.0, 1.0)) * 255.0;
    size_t k = 0;
    while (k + 2 < std::size(kViridis) && u > kViridis[k + 1][0]) ++k;
    const double* lo = kViridis[k];
    const double* hi = kViridis[k + 1];
    const double f = (u - lo[0]) / (hi[0] - lo[0]);
    Rgb8 colour;
    for (int c = 0; c < 3; ++c)
        colour[size_t(c)] =
            uint8_t(std::lround(255.0 * (lo[c + 1] + f * (hi[c + 1] - lo[c + 1]))));
    return colour;
}

HeatmapLayout heatmapLayout(uint32_t width, uint32_t height, uint32_t maxCount,
                            const std::string& title) {
    HeatmapLayout layout;
    // Scale small images up so that the 128-pixel minimum leaves room for five legible labels.
    const uint32_t longest = std::max(std::max(width, height), 1u);
    layout.scale = longest < 128 ? (128 + longest - 1) / longest : 1;
    const uint32_t imageWidth = width * layout.scale;
    const uint32_t imageHeight = height * layout.scale;
    layout.textScale = std::clamp(imageHeight / 256u, 2u, 4u);
    const uint32_t s = layout.textScale;
    const uint32_t margin = 6 * s;
    const uint32_t titleHeight = title.empty() ? 0 : kGlyphHeight * s + margin;

    layout.imageX = margin;
    layout.imageY = margin + titleHeight;
    layout.barX = layout.imageX + imageWidth + margin;
    layout.barY = layout.imageY;
    layout.barWidth = 6 * s;
    layout.barHeight = imageHeight;

    uint32_t labelWidth = 0;
    for (int k = 0; k < kTicks; ++k)
        labelWidth =
            std::max(labelWidth, textWidth(formatTick(tickValue(k, mapRange(maxCount))), s));
    const uint32_t labelRight = layout.barX + layout.barWidth + 3 * s + labelWidth;
    layout.width = std::max(labelRight, margin + textWidth(title, s)) + margin;
    layout.height = layout.imageY + imageHeight + margin;
    return layout;
}

void writeHeatmapPng(const std::filesystem::path& path, uint32_t width, uint32_t height,
                     const std::vector<uint32_t>& counts, const std::string& title) {
    if (width == 0 || height == 0)
        fail("cannot write heat map '", path.string(), "': it is empty (", width, " x ", height,
             ")");
    if (counts.size() != size_t(width) * height)
        fail("cannot write heat map '", path.string(), "': ", counts.size(), " counts for ", width,
             " x ", height);
    const uint32_t maxCount = *std::max_element(counts.begin(), counts.end());
    const uint32_t range = mapRange(maxCount);
    const HeatmapLayout layout = heatmapLayout(width, height, maxCount, title);
    const uint32_t s = layout.textScale;
    Canvas canvas(layout.width, layout.height, kBackground);

    canvas.drawText(layout.imageX, 6 * s, title, s, kInk);
    for (uint32_t y = 0; y < height; ++y)
        for (uint32_t x = 0; x < width; ++x) {
            const uint32_t count = counts[size_t(y) * width + x];
            const Rgb8 colour =
                count == 0 ? kHeatmapMissed : heatmapColour(double(count) / range);
            canvas.fillRect(layout.imageX + int64_t(x) * layout.scale,
                            layout.imageY + int64_t(y) * layout.scale, layout.scale, layout.scale,
                            colour);
        }

    // The bar's rows run from the maximum (top) to 0 (bottom); a one-pixel frame marks its edge.
    const int64_t barX = layout.barX, barY = layout.barY;
    const int64_t barW = layout.barWidth, barH = layout.barHeight;
    canvas.fillRect(barX - 1, barY - 1, barW + 2, barH + 2, kInk);
    for (int64_t row = 0; row < barH; ++row) {
        const double t = barH > 1 ? 1.0 - double(row) / double(barH - 1) : 1.0;
        canvas.fillRect(barX, barY + row, barW, 1, heatmapColour(t));
    }
    const int64_t thick = std::max<int64_t>(s / 2, 1);
    for (int k = 0; k < kTicks; ++k) {
        const double t = tickValue(k, range) / range;
        const int64_t y = barY + std::llround((1.0 - t) * double(barH - 1));
        canvas.fillRect(barX + barW, y - thick / 2, 2 * s, thick, kInk);
        canvas.drawText(barX + barW + 3 * s, y - (kGlyphHeight * s) / 2,
                        formatTick(tickValue(k, range)), s, kInk);
    }

    const std::filesystem::path parent = path.parent_path();
    if (!parent.empty()) {
        std::error_code ec;
        std::filesystem::create_directories(parent, ec);
        if (ec)
            fail("cannot write heat map '", path.string(), "': cannot create folder '",
                 parent.string(), "': ", ec.message());
    }
    png_image png{};
    png.version = PNG_IMAGE_VERSION;
    png.width = layout.width;
    png.height = layout.height;
    png.format = PNG_FORMAT_RGB;
    if (!png_image_write_to_file(&png, path.c_str(), 0, canvas.rgb().data(), 0, nullptr)) {
        const std::string message = png.message;
        png_image_free(&png);
        fail("cannot write heat map PNG '", path.string(), "': ", message);
    }
}

}  // namespace vmls
