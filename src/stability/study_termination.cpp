#include "core/error.h"
#include "stability/study.h"

namespace vmls {

StudyResult studyTermination(const StudyContext& c) {
    fail(c.params.file.string(), ": study 'termination' is not written yet");
}

}  // namespace vmls
