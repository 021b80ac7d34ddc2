# doctest for a cross build: doctest is header-only, so the host's copy
# (Debian's doctest-dev) serves any target. Its own package config would put the
# host's whole /usr/include on the cross compiler's path (and shadow the target's C
# headers), so this one exposes only the doctest/ folder, through a link in the build
# tree. scripts/cross-arm.sh passes -Ddoctest_DIR=<this folder>.
set(_lrc_doctest_header "/usr/include/doctest/doctest.h")
if(NOT EXISTS "${_lrc_doctest_header}")
  set(doctest_FOUND FALSE)
  set(doctest_NOT_FOUND_MESSAGE "${_lrc_doctest_header} is missing (apt-get install doctest-dev)")
  return()
endif()
if(NOT TARGET doctest::doctest)
  set(_lrc_doctest_include "${CMAKE_BINARY_DIR}/host-doctest/include")
  file(MAKE_DIRECTORY "${_lrc_doctest_include}")
  file(CREATE_LINK /usr/include/doctest "${_lrc_doctest_include}/doctest" SYMBOLIC)
  add_library(doctest::doctest INTERFACE IMPORTED)
  set_target_properties(doctest::doctest PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_lrc_doctest_include}")
endif()
set(doctest_FOUND TRUE)
