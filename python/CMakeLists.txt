# The Python package's extension module jaia_aie._core (nanobind), built by scikit-build-core
# from the root pyproject.toml: `pip install .` (docs/python.md). It links the compiled
# libraries statically (built position-independent: the root CMakeLists.txt); nothing else of the C++
# build (tests, benchmarks, the command) is needed: pyproject.toml builds only this target.
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(nanobind CONFIG REQUIRED)

set(JAIA_AIE_PYTHON_LIBRARIES jaia_aie_common jaia_aie_config jaia_aie_log jaia_aie_replay
                              jaia_aie_sim jaia_aie_identify jaia_aie_tune)

# NOMINSIZE: optimise for speed (nanobind's default is -Os), the filters' steps are inlined here.
nanobind_add_module(_core NOMINSIZE
  src/module.cpp src/filters.cpp src/navigation.cpp src/commands.cpp src/geometry.cpp)
target_link_libraries(_core PRIVATE ${JAIA_AIE_PYTHON_LIBRARIES})
# jaia_aie.__version__: the project's version (CMakeLists.txt, its one home; the command's too).
# Defined for the target, not for module.cpp alone: a source with properties of its own would
# leave the unity build.
target_compile_definitions(_core PRIVATE JAIA_AIE_VERSION="${PROJECT_VERSION}")
# One translation unit: the bindings instantiate the same filters and Eigen kernels (compiler
# CPU 61 s as four files, 36 s as one; docs/testing.md, "CI duration").
set_target_properties(_core PROPERTIES UNITY_BUILD ${JAIA_AIE_UNITY_BUILD})
# nanobind's headers as system headers: this project's warnings are for its own code.
target_include_directories(_core SYSTEM PRIVATE ${NB_DIR}/include)
jaia_aie_set_warnings(_core)
# Only a component install (scikit-build-core asks for "python") takes it: the optimised build is
# also the Python build in scripts/test.sh, and its Debian package and plain installs stay without it.
install(TARGETS _core LIBRARY DESTINATION jaia_aie COMPONENT python EXCLUDE_FROM_ALL)
