// Runs a study's reduced sweep (bench/stability/NAME.toml with [quick]) for the stability tests:
// a study that needs a GPU gets the shared validated context (skipped without a device), a
// CPU-only one (StudyInfo::needsGpu false) runs on any machine.
#pragma once

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>

#include "gpu/gpu_fixture.h"
#include "studies/study.h"

namespace vmls::testing {

/// The fixture of one study's tests: a derived fixture names the study in its constructor, so
/// that SetUp knows, before the test runs, whether it needs a device.
class StabilityTest : public ::testing::Test {
protected:
    /// `name`: the study the tests run (findStudy: an unknown one fails the test).
    explicit StabilityTest(std::string name) : m_name(std::move(name)) {}

    /// Asks for a Vulkan device only when the study needs one: without it the test skips, with
    /// it a validation message fails the test (as GpuTest).
    void SetUp() override {
        const StudyInfo& study = findStudy(m_name);
        if (!study.needsGpu) return;
        std::string why;
        m_ctx = sharedContext(&why);
        if (!m_ctx)
            GTEST_SKIP() << "study '" << m_name << "' needs a GPU; no usable Vulkan device: "
                         << why;
        m_baseline.emplace(*m_ctx);
    }
    void TearDown() override {
        if (m_baseline) m_baseline->expectNoNewMessages();
    }

    /// The quick sweep of the study; its CSV and findings go to VMLS_TEST_OUT/NAME.
    StudyResult runQuick() {
        const std::filesystem::path source = VMLS_SOURCE_DIR;
        const StudyParams params =
            loadStudyFile(source / "bench/stability" / (m_name + ".toml"), true);
        const StudyInfo& study = findStudy(m_name);
        const std::filesystem::path out = std::filesystem::path(VMLS_TEST_OUT) / m_name;
        StudyResult r = study.run({params, m_ctx, out});
        writeStudy(study, r, params, out);
        for (const std::string& f : r.findings) std::printf("%s: %s\n", m_name.c_str(), f.c_str());
        return r;
    }

private:
    std::string m_name;
    GpuContext* m_ctx = nullptr;  // null for a CPU-only study
    std::optional<ValidationBaseline> m_baseline;
};

}  // namespace vmls::testing
