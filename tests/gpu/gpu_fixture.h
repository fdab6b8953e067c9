// Shared GoogleTest fixture for GPU tests: one validated Vulkan context per test binary; a test
// fails on any validation message, and a machine without a usable device skips (never passes).
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <optional>

#include "core/error.h"
#include "gpu/vulkan_context.h"

namespace vmls::testing {

inline GpuContext* sharedContext(std::string* whyNot = nullptr) {
    static std::unique_ptr<GpuContext> ctx;
    static std::string reason;
    static bool tried = false;
    if (!tried) {
        tried = true;
        try {
            GpuOptions options;
            options.validation = true;
            ctx = std::make_unique<GpuContext>(options);
        } catch (const std::exception& e) {
            reason = e.what();
        }
    }
    if (whyNot) *whyNot = reason;
    return ctx.get();
}

/// The validation messages a context has counted when a test starts, to fail the test on any it
/// adds (GpuTest and the stability tests).
class ValidationBaseline {
public:
    explicit ValidationBaseline(const GpuContext& ctx)
        : m_ctx(&ctx), m_errors(ctx.validation().errors), m_warnings(ctx.validation().warnings) {}
    void expectNoNewMessages() const {
        EXPECT_EQ(m_ctx->validation().errors, m_errors) << "Vulkan validation errors";
        EXPECT_EQ(m_ctx->validation().warnings, m_warnings) << "Vulkan validation warnings";
    }

private:
    const GpuContext* m_ctx;
    uint32_t m_errors, m_warnings;
};

class GpuTest : public ::testing::Test {
protected:
    void SetUp() override {
        std::string why;
        m_ctx = sharedContext(&why);
        if (!m_ctx) GTEST_SKIP() << "no usable Vulkan device: " << why;
        m_baseline.emplace(*m_ctx);
    }
    void TearDown() override {
        if (m_baseline) m_baseline->expectNoNewMessages();
    }
    GpuContext& ctx() { return *m_ctx; }

private:
    GpuContext* m_ctx = nullptr;
    std::optional<ValidationBaseline> m_baseline;
};

}  // namespace vmls::testing
