#include "core/error.h"
#include "stability/study.h"

namespace vmls {

StudyResult studyDegenerate(const StudyContext& c) {
    fail(c.params.file.string(), ": study 'degenerate' is not written yet");
}

}  // namespace vmls
