// `vmls view SCENE`: the interactive window, and a scripted session for tests.
#pragma once

namespace vmls {

/// Usage lines for the main usage text.
extern const char* const kViewUsage;

/// argv[1] == "view"; parses the rest itself. Returns the exit code; throws Error on bad input,
/// on a missing display and on a device that cannot present.
int runViewCommand(int argc, char** argv);

}  // namespace vmls
