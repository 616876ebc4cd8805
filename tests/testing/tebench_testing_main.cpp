// tebench-testing: the tebench command line with the test methods registered (test_methods.h).
// The harness tests run it (and its worker processes are itself); it is never installed.
#include "harness/cli.h"
#include "tests/testing/test_methods.h"

int main(int argc, char** argv) {
  tebench::registerTestMethods();
  return tebench::tebenchMain(argc, argv);
}
