// The stability studies (docs/stability.md): each finds where a method fails, measures it and
// returns a table, the charts to draw from it and its findings in words. vmls bench runs one from
// its sweep file (bench/stability/*.toml); studies/tests runs the reduced sweeps and asserts.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "io/image_io.h"
#include "io/study_file.h"
#include "reference/reference_renderer.h"

namespace vmls {

class GpuContext;

/// A table of rows with named label (text) and value (number) columns, in insertion order.
class StudyTable {
public:
    struct Row {
        std::vector<std::pair<std::string, std::string>> labels;
        std::vector<std::pair<std::string, double>> values;
        std::string label(const std::string& column) const;
        double value(const std::string& column) const;  // NaN when absent
    };
    Row& add() { return m_rows.emplace_back(); }
    const std::vector<Row>& rows() const { return m_rows; }
    /// Rows whose label `column` equals `value`.
    std::vector<const Row*> where(const std::string& column, const std::string& value) const;
    void writeCsv(const std::filesystem::path& file) const;

private:
    std::vector<Row> m_rows;
};

/// A line chart: y against x, one line per value of `series` (empty: one line), only the rows
/// whose label `filterColumn` is `filterValue` (empty: all).
struct StudyChart {
    std::string file;  // PNG name in the output folder
    std::string title, x, y, series, filterColumn, filterValue;
    bool logX = false, logY = false;
};

struct StudyResult {
    StudyTable table;
    std::vector<StudyChart> charts;
    std::vector<std::string> findings;  // sentences with the figures, for docs/stability.md
};

struct StudyContext {
    const StudyParams& params;
    const GpuContext* gpu;  // null when the study needs none (CPU only)
    std::filesystem::path out;  // folder for extra outputs (images)
};

struct StudyInfo {
    std::string name, title;
    bool needsGpu;
    std::function<StudyResult(const StudyContext&)> run;
};

/// Every study, in the order of docs/stability.md.
const std::vector<StudyInfo>& studies();
/// The study called `name`; throws Error listing the known ones.
const StudyInfo& findStudy(const std::string& name);

/// Writes out/<name>.csv, out/<name>.md (the findings) and out/<name>_charts.json (for
/// bench/plot_stability.py); returns the paths written.
std::vector<std::filesystem::path> writeStudy(const StudyInfo& study, const StudyResult& result,
                                              const StudyParams& params,
                                              const std::filesystem::path& out);

// The studies (one file each).
StudyResult studySupport(const StudyContext& c);
StudyResult studyDegenerate(const StudyContext& c);
StudyResult studyFarFromOrigin(const StudyContext& c);
StudyResult studyLMax(const StudyContext& c);
StudyResult studyTables(const StudyContext& c);
StudyResult studyPoorCells(const StudyContext& c);
StudyResult studyAnisotropy(const StudyContext& c);
StudyResult studyTermination(const StudyContext& c);

/// Shared helpers. Pixels with a non-finite component.
size_t nonFinitePixels(const Image& image);
/// A number with 3 significant digits, for findings.
std::string fmt(double v);
/// The scene with the overrides, prepared (`truth`: the truth scheme) and rendered on the GPU
/// with tables built for it.
Rendering renderScene(const GpuContext& gpu, const std::filesystem::path& scene,
                      const std::vector<std::string>& sets, bool truth = false);

}  // namespace vmls
