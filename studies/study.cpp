#include "studies/study.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

#include "scene/prepared_scene.h"
#include "scene/tables.h"
#include "core/error.h"

namespace fs = std::filesystem;

namespace vmls {

std::string StudyTable::Row::label(const std::string& column) const {
    for (const auto& [k, v] : labels)
        if (k == column) return v;
    return "";
}

double StudyTable::Row::value(const std::string& column) const {
    for (const auto& [k, v] : values)
        if (k == column) return v;
    return std::numeric_limits<double>::quiet_NaN();
}

std::vector<const StudyTable::Row*> StudyTable::where(const std::string& column,
                                                      const std::string& value) const {
    std::vector<const Row*> out;
    for (const Row& r : m_rows)
        if (r.label(column) == value) out.push_back(&r);
    return out;
}

void StudyTable::writeCsv(const fs::path& file) const {
    // Columns: every label, then every value, in order of first appearance.
    std::vector<std::string> labels, values;
    auto addUnique = [](std::vector<std::string>& list, const std::string& name) {
        for (const auto& n : list)
            if (n == name) return;
        list.push_back(name);
    };
    for (const Row& r : m_rows) {
        for (const auto& [k, v] : r.labels) addUnique(labels, k);
        for (const auto& [k, v] : r.values) addUnique(values, k);
    }
    std::ofstream out(file);
    if (!out) fail("cannot write ", file.string());
    size_t column = 0;
    auto next = [&] {
        if (column++ > 0) out << ',';
    };
    // RFC 4180: a field with a comma or a quote is quoted, its quotes doubled.
    auto text = [&](const std::string& t) {
        if (t.find_first_of(",\"") == std::string::npos) {
            out << t;
            return;
        }
        out << '"';
        for (char ch : t) {
            if (ch == '"') out << '"';
            out << ch;
        }
        out << '"';
    };
    for (const auto& n : labels) next(), text(n);
    for (const auto& n : values) next(), text(n);
    out << "\n" << std::setprecision(9);
    for (const Row& r : m_rows) {
        column = 0;
        for (const auto& n : labels) next(), text(r.label(n));
        for (const auto& n : values) {
            next();
            for (const auto& [k, v] : r.values)  // absent: empty; a NaN result shows as nan
                if (k == n) {
                    out << v;
                    break;
                }
        }
        out << "\n";
    }
}

const std::vector<StudyInfo>& studies() {
    static const std::vector<StudyInfo> list = {
        {"support", "MLS support too small", true, studySupport},
        {"degenerate", "Degenerate neighbourhoods", true, studyDegenerate},
        {"far_from_origin", "Far from the origin", true, studyFarFromOrigin},
        {"lmax", "l_max too large", true, studyLMax},
        {"tables", "Table accuracy", true, studyTables},
        {"poor_cells", "Poor cells for the piecewise-linear baseline", false, studyPoorCells},
        {"anisotropy", "Anisotropy", false, studyAnisotropy},
        {"termination", "Early termination and epsilon", true, studyTermination},
    };
    return list;
}

const StudyInfo& findStudy(const std::string& name) {
    std::string known;
    for (const StudyInfo& s : studies()) {
        if (s.name == name) return s;
        if (!known.empty()) known += ", ";
        known += s.name;
    }
    fail("unknown study '", name, "' (known: ", known, ")");
}

std::vector<fs::path> writeStudy(const StudyInfo& study, const StudyResult& result,
                                 const StudyParams& params, const fs::path& out) {
    fs::create_directories(out);
    const fs::path csv = out / (study.name + ".csv");
    const fs::path md = out / (study.name + ".md");
    const fs::path json = out / (study.name + "_charts.json");
    result.table.writeCsv(csv);
    {
        std::ofstream f(md);
        f << "## " << study.title << "\n\n"
          << "Regenerate: `./build/src/app/vmls bench " << params.file.filename().string()
          << (params.quick ? " --quick" : "") << "` (in bench/stability/; writes " << csv.filename().string()
          << " and the charts).\n\n";
        for (const std::string& s : result.findings) f << "- " << s << "\n";
        for (const StudyChart& c : result.charts) f << "\n![" << c.title << "](" << c.file << ")\n";
    }
    {
        // One JSON object per chart, for bench/plot_stability.py.
        auto quote = [](const std::string& s) {
            std::string q = "\"";
            for (char ch : s) {
                if (ch == '"' || ch == '\\') q.push_back('\\');
                q.push_back(ch);
            }
            q.push_back('"');
            return q;
        };
        std::ofstream f(json);
        f << "{\"csv\": " << quote(csv.filename().string()) << ", \"charts\": [";
        for (size_t i = 0; i < result.charts.size(); ++i) {
            const StudyChart& c = result.charts[i];
            f << (i ? ", " : "") << "{\"file\": " << quote(c.file) << ", \"title\": " << quote(c.title)
              << ", \"x\": " << quote(c.x) << ", \"y\": " << quote(c.y) << ", \"series\": "
              << quote(c.series) << ", \"filter_column\": " << quote(c.filterColumn)
              << ", \"filter_value\": " << quote(c.filterValue) << ", \"log_x\": "
              << (c.logX ? "true" : "false") << ", \"log_y\": " << (c.logY ? "true" : "false") << "}";
        }
        f << "]}\n";
    }
    return {csv, md, json};
}

size_t nonFinitePixels(const Image& image) {
    size_t n = 0;
    for (const vec4& p : image.pixels)
        n += !(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && std::isfinite(p.w));
    return n;
}

std::string fmt(double v) {
    std::ostringstream s;
    s << std::setprecision(3) << v;
    return s.str();
}

Rendering renderScene(const GpuContext& gpu, const fs::path& scene,
                      const std::vector<std::string>& sets, bool truth) {
    Prepared p = prepare(scene, sets, truth);
    double ms = 0.0;
    PreintTables tables = buildTables(p, ms);
    SceneRenderer renderer(gpu, p.renderInputs(), tables);
    return renderer.render(makeCameraBasis(p.scene.camera));
}

}  // namespace vmls
