/* Version and build features, fixed at configure time (see io/CMakeLists.txt); the source
 * revision, refreshed at every build (cmake/DolineRevision.cmake). */
#include "doline/io.h"
#include "doline_revision.h"

const char *doline_version(void) { return DOLINE_VERSION_STRING; }

const char *doline_revision(void) { return DOLINE_REVISION_STRING; }

const char *doline_build_features(void) { return DOLINE_FEATURES_STRING; }
