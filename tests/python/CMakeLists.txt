# The Python package's tests (pytest) and examples, run with the interpreter the module is built
# for, the package taken from the build tree (PYTHONPATH = one folder).
if(NOT TARGET apfc_python)
  return()
endif()

set(apfc_py_env_base
  "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
  "APFC_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "APFC_CLI=$<$<TARGET_EXISTS:apfc_cli>:$<TARGET_FILE:apfc_cli>>")
set(apfc_py_env ${apfc_py_env_base} "MPLBACKEND=Agg")

add_test(NAME python_import_build_tree
  COMMAND ${Python3_EXECUTABLE} -c "import apfc; print(apfc.__version__)")
set_tests_properties(python_import_build_tree PROPERTIES ENVIRONMENT "${apfc_py_env}"
  PASS_REGULAR_EXPRESSION "^${PROJECT_VERSION}")

# one ctest entry per test file (they run in parallel under ctest -j)
foreach(name run model errors loop stubs)
  add_test(NAME python_${name}
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
            ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py)
  set_tests_properties(python_${name} PROPERTIES ENVIRONMENT "${apfc_py_env}" TIMEOUT 600)
endforeach()

# the examples, each in its own output folder
set(apfc_examples ${PROJECT_SOURCE_DIR}/examples/python)
foreach(name fig5 custom_loop sweep)
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/example_${name})
  file(MAKE_DIRECTORY ${dir})
  add_test(NAME python_example_${name}
    COMMAND ${Python3_EXECUTABLE} ${apfc_examples}/${name}.py
    WORKING_DIRECTORY ${dir})
  set_tests_properties(python_example_${name} PROPERTIES ENVIRONMENT "${apfc_py_env}"
    TIMEOUT 600)
endforeach()

find_program(APFC_NBCONVERT jupyter-nbconvert)
if(APFC_NBCONVERT)
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/example_tour)
  file(MAKE_DIRECTORY ${dir})
  add_test(NAME python_example_tour
    COMMAND ${APFC_NBCONVERT} --to notebook --execute --ExecutePreprocessor.timeout=600
            --output-dir ${dir} --output tour.ipynb ${apfc_examples}/tour.ipynb
    WORKING_DIRECTORY ${dir})
  set_tests_properties(python_example_tour PROPERTIES ENVIRONMENT "${apfc_py_env_base}"
    TIMEOUT 600)
endif()

# cmake --install into a fresh prefix, then import apfc from there
add_test(NAME python_install_prefix
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_import.sh ${PROJECT_BINARY_DIR}
          ${Python3_EXECUTABLE} ${APFC_PYTHON_INSTALL_DIR} ${PROJECT_VERSION})
set_tests_properties(python_install_prefix PROPERTIES TIMEOUT 300)
