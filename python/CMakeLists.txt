# The Python package `apfc` (pybind11): the compiled module apfc/_apfc and the pure-Python
# front (apfc/__init__.py, type stubs). Built for Debian's /usr/bin/python3 unless
# Python3_EXECUTABLE says otherwise (the python3 first on PATH may be another interpreter).
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the apfc module")
endif()
find_package(Python3 3.8 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 REQUIRED CONFIG)  # with Python3 found, pybind11 uses FindPython's

# where the package goes below the install prefix: Debian's python3 reads /usr/lib/python3/
# dist-packages and PREFIX/lib/python3.X/dist-packages; elsewhere site-packages
execute_process(
  COMMAND ${Python3_EXECUTABLE} -c
    "import sysconfig as s; v = s.get_config_var('py_version_short'); deb = 'deb_system' in s.get_scheme_names(); print('lib/python3/dist-packages' if deb and '${CMAKE_INSTALL_PREFIX}' == '/usr' else 'lib/python' + v + ('/dist-packages' if deb else '/site-packages'))"
  OUTPUT_VARIABLE apfc_python_dir OUTPUT_STRIP_TRAILING_WHITESPACE)
set(APFC_PYTHON_INSTALL_DIR "${apfc_python_dir}" CACHE STRING
  "Install folder of the Python package, relative to CMAKE_INSTALL_PREFIX")

set(APFC_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/apfc)  # PYTHONPATH=build/python
pybind11_add_module(apfc_python MODULE NO_EXTRAS  # no LTO: quicker links on shared machines
  src/module.cpp src/scenario.cpp src/result.cpp src/model.cpp src/controller.cpp src/plant.cpp)
add_library(apfc::python ALIAS apfc_python)
target_link_libraries(apfc_python PRIVATE apfc_scenario)
target_compile_definitions(apfc_python PRIVATE
  APFC_VERSION="${PROJECT_VERSION}"
  APFC_PYTHON_INSTALL_DIR="${APFC_PYTHON_INSTALL_DIR}"
  APFC_FIGURES_SOURCE="${PROJECT_SOURCE_DIR}/apps/apfc/figures.py"
  APFC_FIGURES_INSTALLED="${CMAKE_INSTALL_FULL_DATADIR}/apfc/figures.py")
set_target_properties(apfc_python PROPERTIES
  OUTPUT_NAME _apfc
  LIBRARY_OUTPUT_DIRECTORY ${APFC_PYTHON_PACKAGE_DIR})
foreach(f __init__.py __init__.pyi py.typed)
  configure_file(apfc/${f} ${APFC_PYTHON_PACKAGE_DIR}/${f} COPYONLY)
endforeach()

install(TARGETS apfc_python LIBRARY DESTINATION ${APFC_PYTHON_INSTALL_DIR}/apfc)
install(FILES apfc/__init__.py apfc/__init__.pyi apfc/py.typed
  DESTINATION ${APFC_PYTHON_INSTALL_DIR}/apfc)
