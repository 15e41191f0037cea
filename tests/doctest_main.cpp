// doctest's own runner, for test programs built without the library (main.cpp
// asks the library which ISAs it has).
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>
