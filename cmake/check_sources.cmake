# Every .cc / .h under the library's folders must be in one list of
# cmake/sources.cmake. A file that is not (e.g. added on another branch) is
# still built — sources into nullspace, headers as internal — with a warning
# that names it, so a merge never silently drops a file.
function(nullspace_check_sources)
  set(listed ${NULLSPACE_RUNTIME_SOURCES} ${NULLSPACE_SOURCES}
             ${NULLSPACE_PUBLIC_HEADERS} ${NULLSPACE_INTERNAL_HEADERS})
  set(unlisted_sources)
  set(unlisted_headers)
  foreach(layer ${ARGN})
    file(GLOB_RECURSE found RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
         CONFIGURE_DEPENDS ${layer}/*.cc ${layer}/*.h)
    list(FILTER found EXCLUDE REGEX "_(test|fuzzer)\\.cc$")
    foreach(file ${found})
      if(NOT file IN_LIST listed)
        message(WARNING "${file} is in no list of cmake/sources.cmake; "
                        "built anyway, please add it there")
        if(file MATCHES "\\.cc$")
          list(APPEND unlisted_sources ${file})
        else()
          list(APPEND unlisted_headers ${file})
        endif()
      endif()
    endforeach()
  endforeach()
  set(NULLSPACE_SOURCES ${NULLSPACE_SOURCES} ${unlisted_sources} PARENT_SCOPE)
  set(NULLSPACE_INTERNAL_HEADERS ${NULLSPACE_INTERNAL_HEADERS}
      ${unlisted_headers} PARENT_SCOPE)
endfunction()
