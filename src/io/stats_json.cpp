// JSON text for stats: values are kept pre-formatted, numbers in shortest round-trip form.
#include "io/stats_json.h"

#include "core/quoted.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <system_error>

#include "core/error.h"

namespace vmls {
namespace {

template <class T>
std::string toChars(T value) {
    char buffer[64];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    return std::string(buffer, result.ptr);
}

}  // namespace

std::string jsonString(std::string_view text) { return quotedString(text); }

void JsonObject::setRaw(std::string_view key, std::string json) {
    for (auto& [k, v] : m_entries)
        if (k == key) {
            v = std::move(json);
            return;
        }
    m_entries.emplace_back(std::string(key), std::move(json));
}

void JsonObject::set(std::string_view key, double value) {
    setRaw(key, std::isfinite(value) ? toChars(value) : "null");
}
void JsonObject::set(std::string_view key, int64_t value) { setRaw(key, toChars(value)); }
void JsonObject::set(std::string_view key, uint64_t value) { setRaw(key, toChars(value)); }
void JsonObject::set(std::string_view key, std::string_view value) {
    setRaw(key, jsonString(value));
}
void JsonObject::set(std::string_view key, bool value) { setRaw(key, value ? "true" : "false"); }
void JsonObject::set(std::string_view key, const JsonObject& value) { setRaw(key, value.str(1)); }

std::string JsonObject::str(int indent) const {
    if (m_entries.empty()) return "{}";
    const std::string inner(size_t(indent + 1) * 2, ' ');
    std::string out = "{\n";
    for (size_t n = 0; n < m_entries.size(); ++n) {
        const auto& [key, value] = m_entries[n];
        std::string v = value;
        // Re-indent nested objects, which were formatted at depth 1.
        if (!v.empty() && v.front() == '{' && indent > 0) {
            std::string shifted;
            for (char ch : v) {
                shifted += ch;
                if (ch == '\n') shifted += std::string(size_t(indent) * 2, ' ');
            }
            v = shifted;
        }
        out += inner + jsonString(key) + ": " + v + (n + 1 < m_entries.size() ? ",\n" : "\n");
    }
    return out + std::string(size_t(indent) * 2, ' ') + "}";
}

std::string JsonObject::str() const { return str(0) + "\n"; }

void JsonObject::write(const std::filesystem::path& path) const {
    const std::filesystem::path parent = path.parent_path();
    std::error_code ec;
    if (!parent.empty()) std::filesystem::create_directories(parent, ec);
    if (ec)
        fail("cannot write '", path.string(), "': cannot create folder '", parent.string(),
             "': ", ec.message());
    std::ofstream out(path, std::ios::binary);
    const std::string text = str();
    out.write(text.data(), std::streamsize(text.size()));
    out.close();
    if (!out) fail("cannot write stats file '", path.string(), "'");
}

}  // namespace vmls
