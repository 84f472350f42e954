// Builds the repo's table-driven bad-configuration test, <repo>/test/config_validation_test.cpp
// (kept beside its runner test/config_validation_test.sh), as an executable of this package.
#include "../../../../test/config_validation_test.cpp"  // NOLINT(bugprone-suspicious-include)
