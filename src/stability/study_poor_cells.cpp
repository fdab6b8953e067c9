#include "core/error.h"
#include "stability/study.h"

namespace vmls {

StudyResult studyPoorCells(const StudyContext& c) {
    fail(c.params.file.string(), ": study 'poor_cells' is not written yet");
}

}  // namespace vmls
