// tebench: the command line (harness/cli.cpp), with the method families of this build.
#include "harness/cli.h"

int main(int argc, char** argv) { return tebench::tebenchMain(argc, argv); }
