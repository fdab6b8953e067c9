#include "io/study_file.h"

#include <toml++/toml.h>

#include "core/error.h"

namespace fs = std::filesystem;

namespace vmls {
namespace {

toml::table parseFile(const fs::path& file) {
    try {
        return toml::parse_file(file.string());
    } catch (const toml::parse_error& e) {
        fail(file.string(), ":", e.source().begin.line, ": ", e.description());
    } catch (const std::exception& e) {
        fail(file.string(), ": cannot read: ", e.what());
    }
}

StudyValue valueOf(const fs::path& file, std::string_view key, const toml::node& node) {
    StudyValue v;
    v.line = int(node.source().begin.line);
    auto add = [&](const toml::node& n) {
        if (auto d = n.value<double>()) v.numbers.push_back(*d);
        else if (auto s = n.value<std::string>()) v.strings.push_back(*s);
        else fail(file.string(), ":", n.source().begin.line, ": [study] ", key,
                  " must be a number, a string or a list of them");
    };
    if (const toml::array* a = node.as_array())
        for (const toml::node& n : *a) add(n);
    else add(node);
    if (!v.numbers.empty() && !v.strings.empty())
        fail(file.string(), ":", v.line, ": [study] ", key, " mixes numbers and strings");
    return v;
}

}  // namespace

bool isStudyFile(const fs::path& file) {
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) return false;
    return parseFile(file).contains("study");
}

StudyParams loadStudyFile(const fs::path& file, bool quick) {
    const toml::table root = parseFile(file);
    StudyParams p;
    p.file = file;
    p.quick = quick;
    const toml::table* study = root.get_as<toml::table>("study");
    if (!study) fail(file.string(), ": no [study] table");
    for (auto&& [key, node] : *study) {
        if (key.str() == "name") {
            if (auto s = node.value<std::string>()) p.study = *s;
            else fail(file.string(), ":", node.source().begin.line, ": [study] name must be a string");
        } else {
            p.values[std::string(key.str())] = valueOf(file, key.str(), node);
        }
    }
    if (p.study.empty()) fail(file.string(), ": [study] needs name = \"...\"");
    for (auto&& [key, node] : root)
        if (key.str() != "study" && key.str() != "quick")
            fail(file.string(), ":", key.source().begin.line, ": unknown table [", key.str(),
                 "] (a study file has [study] and [quick])");
    if (quick)
        if (const toml::table* q = root.get_as<toml::table>("quick"))
            for (auto&& [key, node] : *q) {
                if (!p.values.count(std::string(key.str())))
                    fail(file.string(), ":", key.source().begin.line, ": [quick] ", key.str(),
                         " overrides no [study] key");
                p.values[std::string(key.str())] = valueOf(file, key.str(), node);
            }
    return p;
}

void StudyParams::checkKnown(const std::vector<std::string>& known) const {
    for (const auto& [key, v] : values) {
        bool found = false;
        for (const std::string& k : known) found = found || k == key;
        if (!found) {
            std::string list;
            for (const std::string& k : known) {
                if (!list.empty()) list += ", ";
                list += k;
            }
            fail(file.string(), ":", v.line, ": unknown key '", key, "' for study '", study,
                 "' (known: ", list, ")");
        }
    }
}

double StudyParams::number(const std::string& key, double fallback) const {
    auto v = numbers(key, {fallback});
    if (v.size() != 1) fail(file.string(), ":", values.at(key).line, ": [study] ", key, " must be one number");
    return v[0];
}

std::vector<double> StudyParams::numbers(const std::string& key, std::vector<double> fallback) const {
    auto it = values.find(key);
    if (it == values.end()) return fallback;
    if (!it->second.strings.empty() || it->second.numbers.empty())
        fail(file.string(), ":", it->second.line, ": [study] ", key, " must be numbers");
    return it->second.numbers;
}

std::string StudyParams::string(const std::string& key, const std::string& fallback) const {
    auto v = strings(key, {fallback});
    if (v.size() != 1) fail(file.string(), ":", values.at(key).line, ": [study] ", key, " must be one string");
    return v[0];
}

std::vector<std::string> StudyParams::strings(const std::string& key,
                                              std::vector<std::string> fallback) const {
    auto it = values.find(key);
    if (it == values.end()) return fallback;
    if (!it->second.numbers.empty() || it->second.strings.empty())
        fail(file.string(), ":", it->second.line, ": [study] ", key, " must be strings");
    return it->second.strings;
}

fs::path StudyParams::path(const std::string& key, const std::string& fallback) const {
    return (file.parent_path() / string(key, fallback)).lexically_normal();
}

}  // namespace vmls
