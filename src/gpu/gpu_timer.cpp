// The timestamp query pool of a GpuTimer, its commands and the read-back.
#include "gpu/gpu_timer.h"

#include "core/progress.h"

namespace vmls {

GpuTimer::GpuTimer(const GpuContext& ctx)
    : m_periodNs(ctx.timestampPeriodNs()), m_hostStartMs(nowMs()) {
    if (timestamps())
        m_pool = vk::raii::QueryPool(ctx.device(),
                                     vk::QueryPoolCreateInfo({}, vk::QueryType::eTimestamp, 2));
}

void GpuTimer::begin(const vk::raii::CommandBuffer& cmd) const {
    if (!timestamps()) return;
    cmd.resetQueryPool(*m_pool, 0, 2);
    cmd.writeTimestamp(vk::PipelineStageFlagBits::eTopOfPipe, *m_pool, 0);
}

void GpuTimer::end(const vk::raii::CommandBuffer& cmd) const {
    if (timestamps()) cmd.writeTimestamp(vk::PipelineStageFlagBits::eBottomOfPipe, *m_pool, 1);
}

void GpuTimer::collect() {
    if (!timestamps()) return;
    auto [result, ticks] =
        m_pool.getResults<uint64_t>(0, 2, 2 * sizeof(uint64_t), sizeof(uint64_t),
                                    vk::QueryResultFlagBits::e64 | vk::QueryResultFlagBits::eWait);
    if (result == vk::Result::eSuccess) m_gpuMs += double(ticks[1] - ticks[0]) * m_periodNs * 1e-6;
}

double GpuTimer::elapsedMs() const { return timestamps() ? m_gpuMs : nowMs() - m_hostStartMs; }

}  // namespace vmls
