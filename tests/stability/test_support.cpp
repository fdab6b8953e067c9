// Placeholder: the support study's tests.
#include "stability/stability_fixture.h"
