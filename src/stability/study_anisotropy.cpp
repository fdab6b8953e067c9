#include "core/error.h"
#include "stability/study.h"

namespace vmls {

StudyResult studyAnisotropy(const StudyContext& c) {
    fail(c.params.file.string(), ": study 'anisotropy' is not written yet");
}

}  // namespace vmls
