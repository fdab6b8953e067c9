// Progress line and host clock.
#include "core/progress.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <utility>

namespace vmls {
namespace {

thread_local ProgressObserver t_observer;

}  // namespace

ScopedProgressObserver::ScopedProgressObserver(ProgressObserver observer)
    : m_previous(std::exchange(t_observer, std::move(observer))) {}

ScopedProgressObserver::~ScopedProgressObserver() { t_observer = std::move(m_previous); }

Progress::Progress(std::string label, double total)
    : m_label(std::move(label)), m_total(total), m_last(std::chrono::steady_clock::now()) {
    const char* env = std::getenv("VMLS_PROGRESS");
    m_enabled = env ? env[0] == '1' : isatty(2) != 0;
}

void Progress::update(double done) {
    if (m_finished) return;
    auto now = std::chrono::steady_clock::now();
    if (t_observer && (now - m_lastObserved >= std::chrono::milliseconds(200) || done >= m_total)) {
        m_lastObserved = now;
        m_observedEnd = done >= m_total;
        t_observer(m_label, done, m_total);
    }
    if (!m_enabled) return;
    if (now - m_last < std::chrono::milliseconds(200) && done < m_total) return;
    m_last = now;
    double pct = m_total > 0 ? 100.0 * done / m_total : 100.0;
    std::fprintf(stderr, "\r%s: %5.1f%%", m_label.c_str(), pct);
    std::fflush(stderr);
    m_printed = true;
}

void Progress::finish() {
    if (m_finished) return;
    m_finished = true;
    if (t_observer && !m_observedEnd) t_observer(m_label, m_total, m_total);
    if (m_enabled && m_printed) std::fprintf(stderr, "\r%s: done      \n", m_label.c_str());
}

Progress::~Progress() { finish(); }

double nowMs() {
    using namespace std::chrono;
    return duration<double, std::milli>(steady_clock::now().time_since_epoch()).count();
}

}  // namespace vmls
