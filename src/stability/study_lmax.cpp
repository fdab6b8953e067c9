#include "core/error.h"
#include "stability/study.h"

namespace vmls {

StudyResult studyLMax(const StudyContext& c) {
    fail(c.params.file.string(), ": study 'lmax' is not written yet");
}

}  // namespace vmls
