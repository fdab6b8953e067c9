// Runs a study's reduced sweep (bench/stability/NAME.toml with [quick]) for the stability tests,
// on the shared validated GPU context (skipped without a device) or on the CPU.
#pragma once

#include <filesystem>
#include <string>

#include "gpu/gpu_fixture.h"
#include "studies/study.h"

namespace vmls::testing {

class StabilityTest : public GpuTest {
protected:
    /// The quick sweep of study `name`; its CSV and findings go to VMLS_TEST_OUT/NAME.
    StudyResult runQuick(const std::string& name) {
        const std::filesystem::path source = VMLS_SOURCE_DIR;
        const StudyParams params =
            loadStudyFile(source / "bench/stability" / (name + ".toml"), true);
        const StudyInfo& study = findStudy(name);
        const std::filesystem::path out = std::filesystem::path(VMLS_TEST_OUT) / name;
        StudyResult r = study.run({params, study.needsGpu ? &ctx() : nullptr, out});
        writeStudy(study, r, params, out);
        for (const std::string& f : r.findings) std::printf("%s: %s\n", name.c_str(), f.c_str());
        return r;
    }
};

}  // namespace vmls::testing
