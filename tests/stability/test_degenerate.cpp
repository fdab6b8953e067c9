// Placeholder: the degenerate study's tests.
#include "stability/stability_fixture.h"
