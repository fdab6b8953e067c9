// GPU time of recorded work by a pair of timestamp queries around it, with the host's clock where
// the queue has no timestamps.
#pragma once

#include "gpu/vulkan_context.h"

namespace vmls {

/// Sums the GPU time of the work recorded between begin() and end() over the submissions that
/// record them. On a queue without timestamps (GpuContext::timestampPeriodNs() is 0) nothing is
/// recorded and elapsedMs() is the host's time since construction instead.
class GpuTimer {
public:
    explicit GpuTimer(const GpuContext& ctx);

    /// Whether the device times the work (otherwise the host does).
    bool timestamps() const { return m_periodNs > 0.0; }
    /// Records the start of the timed work (resets the two queries, first timestamp at the top of
    /// the pipe).
    void begin(const vk::raii::CommandBuffer& cmd) const;
    /// Records its end (second timestamp, bottom of the pipe).
    void end(const vk::raii::CommandBuffer& cmd) const;
    /// Once the submission that recorded begin() and end() has completed: adds its time (waits for
    /// the query results; adds nothing if the device does not deliver them).
    void collect();
    /// Milliseconds: the collected GPU time, or the host's since construction without timestamps.
    double elapsedMs() const;

private:
    double m_periodNs = 0.0;  // per timestamp tick
    vk::raii::QueryPool m_pool{nullptr};
    double m_gpuMs = 0.0;
    double m_hostStartMs = 0.0;
};

}  // namespace vmls
