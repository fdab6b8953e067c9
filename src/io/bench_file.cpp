// Benchmark-file parsing with toml++: every key checked, errors name the file, line and key.
#include "io/bench_file.h"

#include <toml++/toml.h>

#include <algorithm>

#include "core/error.h"

namespace fs = std::filesystem;

namespace vmls {
namespace {

class BenchParser {
public:
    explicit BenchParser(fs::path file) : m_file(std::move(file)) {}

    BenchFile parse(bool quick) {
        toml::table root;
        try {
            root = toml::parse_file(m_file.string());
        } catch (const toml::parse_error& e) {
            fail(m_file.string(), ":", e.source().begin.line, ": ", e.description());
        } catch (const std::exception& e) {
            fail(m_file.string(), ": cannot read: ", e.what());
        }
        BenchFile b;
        b.file = m_file;
        // Defaults of every scene, from [bench].
        BenchScene defaults;
        for (auto&& [key, node] : root) {
            const std::string_view name = key.str();
            if (name == "bench") {
                for (auto&& [k, v] : table(node, "[bench]")) {
                    const std::string what = cat("[bench] ", k.str());
                    if (k.str() == "size") b.size = count(v, what, 8, 8192);
                    else if (k.str() == "repeats") b.repeats = count(v, what, 1, 100);
                    else if (k.str() == "warmup") b.warmup = count(v, what, 0, 100);
                    else if (!sweepKey(k.str(), v, what, defaults))
                        unknown(k, "bench", "size, repeats, warmup, truth_step, standard_steps, adaptive, "
                                "subdivisions, auto_targets");
                }
            } else if (name == "reconstruction") {
                for (auto& t : tables(node, "[[reconstruction]]")) {
                    BenchReconstruction r;
                    for (auto&& [k, v] : *t) {
                        const std::string what = cat("[[reconstruction]] ", k.str());
                        if (k.str() == "name") r.name = string(v, what);
                        else if (k.str() == "set") r.sets = strings(v, what);
                        else unknown(k, "reconstruction", "name, set");
                    }
                    if (r.name.empty()) failAt(*t, "[[reconstruction]] needs a name");
                    b.reconstructions.push_back(r);
                }
            } else if (name == "scene") {
                // Parsed below, once the [bench] defaults are known.
            } else if (name == "quality") {
                parseQuality(table(node, "[quality]"), b.quality);
            } else if (name == "quick") {
                // Applied below.
            } else {
                unknown(key, "", "bench, reconstruction, scene, quality, quick");
            }
        }
        if (const toml::node* node = root.get("scene")) {
            for (auto& t : tables(*node, "[[scene]]")) {
                BenchScene s = defaults;
                for (auto&& [k, v] : *t) {
                    const std::string what = cat("[[scene]] ", k.str());
                    if (k.str() == "name") s.name = string(v, what);
                    else if (k.str() == "file") s.file = m_file.parent_path() / string(v, what);
                    else if (k.str() == "set") s.sets = strings(v, what);
                    else if (k.str() == "analytic") s.analytic = boolean(v, what);
                    else if (k.str() == "reconstructions") s.reconstructions = strings(v, what);
                    else if (!sweepKey(k.str(), v, what, s))
                        unknown(k, "scene", "name, file, set, analytic, reconstructions, truth_step, "
                                "standard_steps, adaptive, subdivisions, auto_targets");
                }
                if (s.name.empty() || s.file.empty())
                    failAt(*t, "[[scene]] needs a name and a file");
                b.scenes.push_back(s);
            }
        }
        // Every scene's reconstructions exist (default: all of them).
        if (b.reconstructions.empty()) b.reconstructions.push_back({"default", {}});
        for (auto& s : b.scenes)
            if (s.reconstructions.empty())
                for (auto& r : b.reconstructions) s.reconstructions.push_back(r.name);
        if (quick) {
            if (const toml::node* node = root.get("quick")) applyQuick(table(*node, "[quick]"), b);
        }
        for (auto& s : b.scenes) {
            for (auto& name : s.reconstructions)
                if (std::none_of(b.reconstructions.begin(), b.reconstructions.end(),
                                 [&](auto& r) { return r.name == name; }))
                    fail(m_file.string(), ": scene '", s.name, "' names reconstruction '", name,
                         "', which no [[reconstruction]] defines");
            if (s.standardSteps.empty() && s.adaptive.empty())
                fail(m_file.string(), ": scene '", s.name,
                     "' has neither standard_steps nor adaptive configurations");
        }
        if (b.scenes.empty() && !b.quality.enabled)
            fail(m_file.string(), ": no [[scene]] and no [quality]: nothing to measure");
        return b;
    }

private:
    fs::path m_file;

    template <class... Args>
    [[noreturn]] void failAt(const toml::node& node, Args&&... args) const {
        fail(m_file.string(), ":", node.source().begin.line, ": ", std::forward<Args>(args)...);
    }
    [[noreturn]] void unknown(const toml::key& key, std::string_view table,
                              std::string_view known) const {
        fail(m_file.string(), ":", key.source().begin.line, ": unknown key '", key.str(), "'",
             table.empty() ? "" : cat(" in [", table, "]"), " (known: ", known, ")");
    }
    const toml::table& table(const toml::node& node, const std::string& what) const {
        if (!node.is_table()) failAt(node, what, " must be a table");
        return *node.as_table();
    }
    std::vector<const toml::table*> tables(const toml::node& node, const std::string& what) const {
        const toml::array* a = node.as_array();
        if (!a) failAt(node, what, " must be an array of tables");
        std::vector<const toml::table*> out;
        for (auto& e : *a) {
            if (!e.is_table()) failAt(e, what, " entries must be tables");
            out.push_back(e.as_table());
        }
        return out;
    }
    double number(const toml::node& node, const std::string& what) const {
        if (auto v = node.value<double>()) return *v;
        failAt(node, what, " must be a number");
    }
    double positive(const toml::node& node, const std::string& what) const {
        double v = number(node, what);
        if (!(v > 0.0) || !std::isfinite(v)) failAt(node, what, " = ", v, " must be > 0");
        return v;
    }
    uint32_t count(const toml::node& node, const std::string& what, int64_t lo, int64_t hi) const {
        auto v = node.value<int64_t>();
        if (!v || !node.is_integer()) failAt(node, what, " must be an integer");
        if (*v < lo || *v > hi) failAt(node, what, " = ", *v, " must be in ", lo, " .. ", hi);
        return uint32_t(*v);
    }
    bool boolean(const toml::node& node, const std::string& what) const {
        if (auto v = node.value<bool>()) return *v;
        failAt(node, what, " must be true or false");
    }
    std::string string(const toml::node& node, const std::string& what) const {
        if (auto v = node.value<std::string>()) return *v;
        failAt(node, what, " must be a string");
    }
    const toml::array& array(const toml::node& node, const std::string& what) const {
        if (!node.is_array()) failAt(node, what, " must be an array");
        return *node.as_array();
    }
    std::vector<std::string> strings(const toml::node& node, const std::string& what) const {
        std::vector<std::string> out;
        for (auto& e : array(node, what)) out.push_back(string(e, what));
        return out;
    }
    std::vector<double> positives(const toml::node& node, const std::string& what) const {
        std::vector<double> out;
        for (auto& e : array(node, what)) out.push_back(positive(e, what));
        return out;
    }
    std::vector<double> targets(const toml::node& node, const std::string& what) const {
        std::vector<double> out;
        for (auto& e : array(node, what)) {
            const double t = positive(e, what);
            if (t > 1.0) failAt(e, what, " = ", t, " must be in (0, 1] (an RMSE target)");
            out.push_back(t);
        }
        return out;
    }
    std::vector<BenchAdaptive> adaptives(const toml::node& node, const std::string& what) const {
        std::vector<BenchAdaptive> out;
        for (auto& e : array(node, what)) {
            const std::string entry = what + " entry";
            const toml::array& t = array(e, entry);
            if (t.size() != 3) failAt(e, entry, " must be [l_min, l_max, epsilon]");
            BenchAdaptive a{positive(t[0], entry), positive(t[1], entry), positive(t[2], entry)};
            if (a.lMax < a.lMin) failAt(e, entry, ": l_max ", a.lMax, " < l_min ", a.lMin);
            out.push_back(a);
        }
        return out;
    }
    /// Keys a scene shares with [bench] and [quick]; false if `key` is not one of them.
    bool sweepKey(std::string_view key, const toml::node& v, const std::string& what,
                  BenchScene& s) const {
        if (key == "truth_step") s.truthStep = positive(v, what);
        else if (key == "standard_steps") s.standardSteps = positives(v, what);
        else if (key == "adaptive") s.adaptive = adaptives(v, what);
        else if (key == "subdivisions") {
            s.subdivisions = options<Subdivision>(v, what, "subdivision");
            if (s.subdivisions.empty()) failAt(v, what, " must name at least one subdivision");
        } else if (key == "auto_targets") s.autoTargets = targets(v, what);
        else return false;
        return true;
    }
    /// A list of an option's scene-file spellings (OptionNames).
    template <Option E>
    std::vector<E> options(const toml::node& v, const std::string& what,
                           std::string_view option) const {
        std::vector<E> values;
        for (auto& name : strings(v, what)) {
            const std::optional<E> value = optionFromString<E>(name);
            if (!value) {
                std::string known;
                for (std::string_view n : optionNames<E>())
                    known += cat(known.empty() ? "" : ", ", n);
                failAt(v, what, ": unknown ", option, " '", name, "' (", known, ")");
            }
            values.push_back(*value);
        }
        return values;
    }
    void parseQuality(const toml::table& t, BenchQuality& q) const {
        q.enabled = true;
        for (auto&& [k, v] : t) {
            const std::string what = cat("[quality] ", k.str());
            if (k.str() == "points") q.points = count(v, what, 1, 100000000);
            else if (k.str() == "seed") q.seed = count(v, what, 0, 1 << 30);
            else if (k.str() == "supports") q.supports = positives(v, what);
            else if (k.str() == "bases") q.bases = options<Basis>(v, what, "basis");
            else if (k.str() == "weights") q.weights = options<Weight>(v, what, "weight");
            else {
                unknown(k, "quality", "points, seed, supports, bases, weights");
            }
        }
    }
    void applyQuick(const toml::table& t, BenchFile& b) const {
        for (auto&& [k, v] : t) {
            const std::string what = cat("[quick] ", k.str());
            const std::string_view key = k.str();
            if (key == "size") b.size = count(v, what, 8, 8192);
            else if (key == "repeats") b.repeats = count(v, what, 1, 100);
            else if (key == "warmup") b.warmup = count(v, what, 0, 100);
            else if (key == "quality_points") b.quality.points = count(v, what, 1, 100000000);
            else if (key == "scenes") {
                std::vector<std::string> keep = strings(v, what);
                std::erase_if(b.scenes, [&](const BenchScene& s) {
                    return std::find(keep.begin(), keep.end(), s.name) == keep.end();
                });
            } else if (key == "reconstructions") {
                std::vector<std::string> keep = strings(v, what);
                for (auto& s : b.scenes)
                    std::erase_if(s.reconstructions, [&](const std::string& r) {
                        return std::find(keep.begin(), keep.end(), r) == keep.end();
                    });
            } else if (key == "truth_step" || key == "standard_steps" || key == "adaptive" ||
                       key == "subdivisions" || key == "auto_targets") {
                for (auto& s : b.scenes) sweepKey(key, v, what, s);
            } else {
                unknown(k, "quick", "size, repeats, warmup, quality_points, scenes, "
                        "reconstructions, truth_step, standard_steps, adaptive, subdivisions, "
                        "auto_targets");
            }
        }
    }
};

}  // namespace

BenchFile loadBenchFile(const fs::path& path, bool quick) {
    return BenchParser(path).parse(quick);
}

}  // namespace vmls
