// Progress reporting for long work: a single updating line on stderr, silent when not a terminal
// unless VMLS_PROGRESS=1, and an observer that embedders (the Python module) install.
#pragma once

#include <chrono>
#include <functional>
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
    std::chrono::steady_clock::time_point m_lastObserved;
    bool m_observedEnd = false;
};

/// Called with (label, done, total) by every Progress of the calling thread at most every 200 ms
/// and once at the end (done = total), whether or not the line shows.
using ProgressObserver = std::function<void(const std::string&, double, double)>;

/// Installs `observer` for the calling thread while it lives (restores the previous one after).
class ScopedProgressObserver {
public:
    explicit ScopedProgressObserver(ProgressObserver observer);
    ~ScopedProgressObserver();
    ScopedProgressObserver(const ScopedProgressObserver&) = delete;
    ScopedProgressObserver& operator=(const ScopedProgressObserver&) = delete;

private:
    ProgressObserver m_previous;
};

/// Milliseconds since an arbitrary start, for host timings (table_ms, build times).
double nowMs();

}  // namespace vmls
