cmake_minimum_required(VERSION 3.18)
# ctest: no installed header includes a header that is not installed, or
# names the internal namespace (its declarations are not installed either).
#   cmake -DSOURCE_DIR=… -DPUBLIC_HEADERS="a.h;b.h" -DINTERNAL_HEADERS="…"
#         -P cmake/check_installed_headers.cmake
# An include "X" or <nullspace/X> that names a header of the project (in
# either list) must name a public one; nullspace/version.h is generated and
# public. Fails listing every offending include.
set(errors)
set(public ${PUBLIC_HEADERS} version.h nullspace.h)
foreach(header ${PUBLIC_HEADERS})
  file(STRINGS ${SOURCE_DIR}/${header} internal_uses REGEX "internal::|namespace internal")
  foreach(line ${internal_uses})
    string(STRIP "${line}" line)
    list(APPEND errors "${header} names the internal namespace: ${line}")
  endforeach()
  file(STRINGS ${SOURCE_DIR}/${header} lines REGEX "^[ \t]*#[ \t]*include")
  foreach(line ${lines})
    if(NOT line MATCHES "#[ \t]*include[ \t]*[<\"]([^>\"]+)[>\"]")
      continue()
    endif()
    set(included ${CMAKE_MATCH_1})
    string(REGEX REPLACE "^nullspace/" "" relative "${included}")
    if(relative IN_LIST public)
      continue()
    endif()
    if(relative IN_LIST INTERNAL_HEADERS OR EXISTS ${SOURCE_DIR}/${relative})
      list(APPEND errors "${header} includes ${included}, which is not installed")
    endif()
  endforeach()
endforeach()
list(LENGTH PUBLIC_HEADERS count)
if(errors)
  string(REPLACE ";" "\n  " text "${errors}")
  message(FATAL_ERROR "installed headers use internal ones:\n  ${text}")
endif()
message(STATUS "${count} installed headers include only installed headers")
