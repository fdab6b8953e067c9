// A small ordered JSON object writer for the stats a render reports (timings, counts, settings).
#pragma once

#include <concepts>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace vmls {

/// Keys in insertion order; setting an existing key replaces its value in place.
class JsonObject {
public:
    /// A number; NaN and infinities are written as null.
    void set(std::string_view key, double value);
    void set(std::string_view key, int64_t value);
    void set(std::string_view key, uint64_t value);
    /// Any other integer type (int, uint32_t, size_t...) as int64 or uint64.
    template <std::integral T>
        requires(!std::same_as<T, bool>)
    void set(std::string_view key, T value) {
        if constexpr (std::is_signed_v<T>)
            set(key, int64_t(value));
        else
            set(key, uint64_t(value));
    }
    /// A string (UTF-8), escaped as JSON requires.
    void set(std::string_view key, std::string_view value);
    void set(std::string_view key, const std::string& value) { set(key, std::string_view(value)); }
    void set(std::string_view key, const char* value) { set(key, std::string_view(value)); }
    void set(std::string_view key, bool value);
    /// A nested object.
    void set(std::string_view key, const JsonObject& value);

    bool empty() const { return m_entries.empty(); }
    /// The object as indented JSON text ending in a newline.
    std::string str() const;
    /// Writes str() to path, creating missing parent folders; throws Error naming the file.
    void write(const std::filesystem::path& path) const;

private:
    void setRaw(std::string_view key, std::string json);
    std::string str(int indent) const;

    std::vector<std::pair<std::string, std::string>> m_entries;  // key, JSON text of the value
};

/// `text` as a quoted JSON string.
std::string jsonString(std::string_view text);

}  // namespace vmls
