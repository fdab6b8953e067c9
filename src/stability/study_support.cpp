#include "core/error.h"
#include "stability/study.h"

namespace vmls {

StudyResult studySupport(const StudyContext& c) {
    fail(c.params.file.string(), ": study 'support' is not written yet");
}

}  // namespace vmls
