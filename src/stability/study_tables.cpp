#include "core/error.h"
#include "stability/study.h"

namespace vmls {

StudyResult studyTables(const StudyContext& c) {
    fail(c.params.file.string(), ": study 'tables' is not written yet");
}

}  // namespace vmls
