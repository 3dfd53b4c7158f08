/* Version and build features, fixed at configure time (see io/CMakeLists.txt). */
#include "doline/io.h"

const char *doline_version(void) { return DOLINE_VERSION_STRING; }

const char *doline_build_features(void) { return DOLINE_FEATURES_STRING; }
