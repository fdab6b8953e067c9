// Error type of vmls: every failure the user can cause is an Error with a sentence that names the
// file, key or parameter and says what is wrong; main() catches it once and exits non-zero.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace vmls {

/// A user-facing failure: the message is a full sentence (file/key first, then the problem).
class Error : public std::runtime_error {
public:
    explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// Concatenates any streamable values into a string (GCC 12 has no <format>).
template <class... Args>
std::string cat(Args&&... args) {
    std::ostringstream s;
    s.precision(10);
    (s << ... << std::forward<Args>(args));
    return s.str();
}

/// Throws Error with the concatenation of args.
template <class... Args>
[[noreturn]] void fail(Args&&... args) {
    throw Error(cat(std::forward<Args>(args)...));
}

}  // namespace vmls
