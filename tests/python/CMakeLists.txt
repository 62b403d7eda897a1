# The Python client's tests (tests/python/**/*_test.py, pytest from Debian's python3-pytest), one CTest
# test per file, run by MUDCRACK_PYTHON with the package source and its generated stubs on PYTHONPATH.
# Labels as for the C++ tests: named *_integration_test.py (a real mudcrackd) → integration, else unit.
file(GLOB_RECURSE MUDCRACK_PY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.py)
foreach(src ${MUDCRACK_PY_TESTS})
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${src})
  string(REGEX REPLACE "\\.py$" "" name ${rel})
  string(REPLACE "/" "_" name "python_${name}")
  if(rel MATCHES "_integration_test\\.py$")
    set(label integration)
  else()
    set(label unit)
  endif()
  add_test(NAME ${name}
           COMMAND ${MUDCRACK_PYTHON} -m pytest -q -p no:cacheprovider --import-mode=importlib
                   -W "ignore:invalid escape sequence:DeprecationWarning"  # pytz of Debian 12, imported by pandas
                   --rootdir ${CMAKE_CURRENT_SOURCE_DIR} ${src}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(${name} PROPERTIES LABELS ${label} TIMEOUT 600 ENVIRONMENT
    "PYTHONPATH=${PROJECT_SOURCE_DIR}/python:${PROJECT_BINARY_DIR}/python;MUDCRACK_BIN_DIR=${PROJECT_BINARY_DIR}/bin;PYTHONPYCACHEPREFIX=${PROJECT_BINARY_DIR}/pycache;OMP_WAIT_POLICY=passive")
endforeach()
