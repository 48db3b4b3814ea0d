# The Python module `nullspace` (pybind11): a compiled core,
# nullspace._nullspace (bindings.cc), and the pure-Python package around it
# (python/nullspace/: fit's options, logging, scikit-learn estimators).
# The package is assembled in ${CMAKE_BINARY_DIR}/python, so that
# PYTHONPATH=build/python makes `import nullspace` work from the build tree.

set(NULLSPACE_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/nullspace)

# NO_EXTRAS: no link-time optimisation (the library it links is not built
# with it; LTO only slows the link).
pybind11_add_module(nullspace_python MODULE NO_EXTRAS bindings.cc)
set_target_properties(nullspace_python PROPERTIES
  OUTPUT_NAME _nullspace
  LIBRARY_OUTPUT_DIRECTORY ${NULLSPACE_PYTHON_PACKAGE_DIR})
target_link_libraries(nullspace_python PRIVATE nullspace)
target_compile_options(nullspace_python PRIVATE -Wall -Wextra)

# The pure-Python files, copied next to the compiled core on every build.
file(GLOB NULLSPACE_PYTHON_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/nullspace/*.py)
set(copied)
foreach(src ${NULLSPACE_PYTHON_SOURCES})
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${NULLSPACE_PYTHON_PACKAGE_DIR}/${name}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src}
            ${NULLSPACE_PYTHON_PACKAGE_DIR}/${name}
    DEPENDS ${src})
  list(APPEND copied ${NULLSPACE_PYTHON_PACKAGE_DIR}/${name})
endforeach()
add_custom_target(nullspace_python_files ALL DEPENDS ${copied})
add_dependencies(nullspace_python nullspace_python_files)

# `cmake --install` puts the package into the interpreter's site-packages
# for local packages (sysconfig's platlib, where pip installs:
# /usr/local/lib/python3.11/dist-packages on Debian 12), kept relative to
# the install prefix when it lies under it, so that --prefix P installs
# into P/lib/python3.11/dist-packages instead (then on PYTHONPATH).
# -DNULLSPACE_PYTHON_INSTALL_DIR=... chooses another folder.
execute_process(
  COMMAND ${Python3_EXECUTABLE} -c
          "import sysconfig; print(sysconfig.get_path('platlib'))"
  OUTPUT_VARIABLE python_platlib OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT python_platlib)
  set(python_platlib ${Python3_SITEARCH})
endif()
string(FIND "${python_platlib}" "${CMAKE_INSTALL_PREFIX}/" under_prefix)
if(under_prefix EQUAL 0)
  file(RELATIVE_PATH python_platlib ${CMAKE_INSTALL_PREFIX} ${python_platlib})
endif()
set(NULLSPACE_PYTHON_INSTALL_DIR ${python_platlib} CACHE PATH
    "Where cmake --install puts the Python package nullspace")
install(TARGETS nullspace_python
        LIBRARY DESTINATION ${NULLSPACE_PYTHON_INSTALL_DIR}/nullspace)
install(FILES ${NULLSPACE_PYTHON_SOURCES}
        DESTINATION ${NULLSPACE_PYTHON_INSTALL_DIR}/nullspace)

# One ctest per test file (python/tests/test_*.py), run by Debian's
# interpreter with the build tree's package first on the path; they need
# numpy and pytest (python3-numpy, python3-pytest).
if(NULLSPACE_BUILD_TESTS)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy, pytest"
                  RESULT_VARIABLE python_test_modules OUTPUT_QUIET ERROR_QUIET)
  if(NOT python_test_modules EQUAL 0)
    message(WARNING "nullspace: ${Python3_EXECUTABLE} lacks numpy or pytest "
            "(python3-numpy, python3-pytest): the Python tests are not run")
  endif()
endif()
if(NULLSPACE_BUILD_TESTS AND python_test_modules EQUAL 0)
  file(GLOB NULLSPACE_PYTHON_TESTS CONFIGURE_DEPENDS
       ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(test ${NULLSPACE_PYTHON_TESTS})
    get_filename_component(name ${test} NAME_WE)
    add_test(NAME python.${name}
      COMMAND ${Python3_EXECUTABLE} -m pytest -q --tb=short
              -p no:cacheprovider ${test}
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    set_tests_properties(python.${name} PROPERTIES TIMEOUT 900 ENVIRONMENT
      "PYTHONPATH=${CMAKE_BINARY_DIR}/python;NULLSPACE_APP=$<TARGET_FILE:nullspace_app>;NULLSPACE_SOURCE_DIR=${CMAKE_SOURCE_DIR};MPLBACKEND=Agg")
  endforeach()
endif()
