// A stability study's sweep file (bench/stability/*.toml, run by vmls bench): [study] names the
// study and holds its parameters; [quick] replaces some for the reduced sweep of CTest.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace vmls {

/// One parameter: a number, a string, or a list of either (a scalar is a list of one).
struct StudyValue {
    std::vector<double> numbers;
    std::vector<std::string> strings;
    int line = 0;
};

class StudyParams {
public:
    std::filesystem::path file;
    std::string study;  // [study] name
    bool quick = false;
    std::map<std::string, StudyValue> values;

    /// Throws Error naming the file and line of the first key not in `known`.
    void checkKnown(const std::vector<std::string>& known) const;
    double number(const std::string& key, double fallback) const;
    std::vector<double> numbers(const std::string& key, std::vector<double> fallback) const;
    std::string string(const std::string& key, const std::string& fallback) const;
    std::vector<std::string> strings(const std::string& key, std::vector<std::string> fallback) const;
    /// A file path, relative to the sweep file's folder.
    std::filesystem::path path(const std::string& key, const std::string& fallback) const;
};

/// True when the TOML file has a [study] table (a stability sweep, not a Table 1 benchmark).
bool isStudyFile(const std::filesystem::path& file);

/// Reads [study] (name and parameters) and, when `quick`, applies [quick] over it. Throws Error
/// naming the file and line on a syntax error, a missing name, or a value that is not a number,
/// a string or a flat list of them.
StudyParams loadStudyFile(const std::filesystem::path& file, bool quick);

}  // namespace vmls
