// A string quoted with the escapes JSON and TOML basic strings share.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>

namespace vmls {

/// `text` in double quotes: quote, backslash and control characters escaped (\b \f \n \r \t,
/// others as \u00XX), the rest (UTF-8) as is. Valid as a JSON string and a TOML basic string.
inline std::string quotedString(std::string_view text) {
    std::string out = "\"";
    for (char ch : text) {
        const auto c = static_cast<unsigned char>(ch);
        switch (ch) {
            case '"': out += "\\\""; break;
            case '\\': out += "\\\\"; break;
            case '\b': out += "\\b"; break;
            case '\f': out += "\\f"; break;
            case '\n': out += "\\n"; break;
            case '\r': out += "\\r"; break;
            case '\t': out += "\\t"; break;
            default:
                if (c < 0x20 || c == 0x7f) {
                    char buffer[8];
                    std::snprintf(buffer, sizeof buffer, "\\u%04x", unsigned(c));
                    out += buffer;
                } else {
                    out += ch;
                }
        }
    }
    return out + "\"";
}

}  // namespace vmls
