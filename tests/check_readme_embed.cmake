# The README's library example must be demos/embed.cpp, verbatim, so the
# example the README shows is the one a test builds and runs.
#   cmake -DREADME=README.md -DSOURCE=demos/embed.cpp -P check_readme_embed.cmake
file(READ "${README}" readme)
file(READ "${SOURCE}" source)
string(FIND "${readme}" "```cpp\n${source}```" at)
if(at EQUAL -1)
  message(FATAL_ERROR "${README}: expected a ```cpp block holding ${SOURCE} verbatim")
endif()
