// Shared GoogleTest fixture for GPU tests: one validated Vulkan context per test binary; a test
// fails on any validation message, and a machine without a usable device skips (never passes).
#pragma once

#include <gtest/gtest.h>

#include <memory>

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

class GpuTest : public ::testing::Test {
protected:
    void SetUp() override {
        std::string why;
        m_ctx = sharedContext(&why);
        if (!m_ctx) GTEST_SKIP() << "no usable Vulkan device: " << why;
        m_errors = m_ctx->validation().errors;
        m_warnings = m_ctx->validation().warnings;
    }
    void TearDown() override {
        if (!m_ctx) return;
        EXPECT_EQ(m_ctx->validation().errors, m_errors) << "Vulkan validation errors";
        EXPECT_EQ(m_ctx->validation().warnings, m_warnings) << "Vulkan validation warnings";
    }
    GpuContext& ctx() { return *m_ctx; }

private:
    GpuContext* m_ctx = nullptr;
    uint32_t m_errors = 0, m_warnings = 0;
};

}  // namespace vmls::testing
