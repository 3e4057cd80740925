# The Python module's tests (label python): pytest from Debian's python3-pytest, one CTest test
# per file, the module on PYTHONPATH and the command line to compare with.

set(python_test_environment
  PYTHONPATH=$<TARGET_FILE_DIR:trajex_python>
  PYTHONDONTWRITEBYTECODE=1
  TRAJEX_DEFAULT_DATA_DIR=${TRAJEX_DEFAULT_DATA_DIR}
  TRAJEX_PROJECT_DATA_DIR=${PROJECT_SOURCE_DIR}/data)
if(TARGET trajex)
  list(APPEND python_test_environment TRAJEX_CLI=$<TARGET_FILE:trajex>)
endif()

foreach(name take errors operations example)
  add_test(NAME python.${name}
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
            ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py)
  set_tests_properties(python.${name} PROPERTIES LABELS python
    ENVIRONMENT "${python_test_environment}" TIMEOUT 600)
endforeach()
