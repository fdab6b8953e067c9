#include "core/error.h"
#include "stability/study.h"

namespace vmls {

StudyResult studyFarFromOrigin(const StudyContext& c) {
    fail(c.params.file.string(), ": study 'far_from_origin' is not written yet");
}

}  // namespace vmls
