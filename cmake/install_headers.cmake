# Installs the C++ package's headers: the facade GEAROPT_HEADER_ROOT (src/api/gearopt.hpp) and
# every header it includes, found by following its quoted includes, under
# GEAROPT_INCLUDE_DESTINATION (include/gearopt). Each is installed with its quoted includes
# rewritten as <gearopt/…>, so that a consumer's include path holds include/ alone and sees the
# headers only under gearopt/: src/api/gearopt.hpp → <gearopt/gearopt.hpp>, models/x.hpp →
# <gearopt/models/x.hpp>, src/analysis/x.hpp → <gearopt/analysis/x.hpp>. Run by `cmake --install`
# (install(SCRIPT) in CMakeLists.txt, after install(CODE) has set the three variables).
cmake_policy(PUSH)
cmake_policy(VERSION 3.20)

# The installed path of a source header, relative to include/gearopt.
function(gearopt_installed_name source out)
  if(source STREQUAL GEAROPT_HEADER_ROOT)
    set(name "gearopt.hpp")
  else()
    string(REGEX REPLACE "^src/" "" name "${source}")
  endif()
  set(${out} "${name}" PARENT_SCOPE)
endfunction()

set(pending "${GEAROPT_HEADER_ROOT}")
set(done "")
set(destination "$ENV{DESTDIR}${CMAKE_INSTALL_PREFIX}/${GEAROPT_INCLUDE_DESTINATION}")
while(pending)
  list(POP_FRONT pending header)
  if(header IN_LIST done)
    continue()
  endif()
  list(APPEND done "${header}")
  file(READ "${GEAROPT_SOURCE_DIR}/${header}" text)
  # Every quoted include is one of ours: follow it and rewrite it.
  string(REGEX MATCHALL "#include \"[^\"]+\"" includes "${text}")
  foreach(line IN LISTS includes)
    string(REGEX REPLACE "#include \"([^\"]+)\"" "\\1" included "${line}")
    if(NOT EXISTS "${GEAROPT_SOURCE_DIR}/${included}")
      message(FATAL_ERROR "${header} includes ${included}, which is not in the source tree")
    endif()
    list(APPEND pending "${included}")
    gearopt_installed_name("${included}" name)
    string(REPLACE "${line}" "#include <gearopt/${name}>" text "${text}")
  endforeach()
  gearopt_installed_name("${header}" name)
  message(STATUS "Installing: ${destination}/${name}")
  file(WRITE "${destination}/${name}" "${text}")
  list(APPEND CMAKE_INSTALL_MANIFEST_FILES "${destination}/${name}")
endwhile()
cmake_policy(POP)
