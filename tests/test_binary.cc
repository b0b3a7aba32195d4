// The stylecost program's path, compiled into this file alone: build/ and build-mumps/ differ
// in it, and a path in every test file's flags would make ccache miss them all (.ci/run).
#include "tests/test_util.h"

namespace stylecost::test {

const char* StylecostBinary() { return STYLECOST_BINARY; }

}  // namespace stylecost::test
