// Progress reporting for long work: a single updating line on stderr, silent when not a terminal
// unless VMLS_PROGRESS=1.
#pragma once

#include <chrono>
#include <string>

namespace vmls {

/// Reports "label: done/total" at most every 200 ms; finish() ends the line.
class Progress {
public:
    Progress(std::string label, double total);
    void update(double done);
    void finish();
    ~Progress();

private:
    std::string m_label;
    double m_total;
    bool m_enabled;
    bool m_finished = false;
    bool m_printed = false;
    std::chrono::steady_clock::time_point m_last;
};

/// Milliseconds since an arbitrary start, for host timings (table_ms, build times).
double nowMs();

}  // namespace vmls
