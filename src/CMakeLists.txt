# Compiled parts. Each component owns its directory; the filter headers never link Ceres.
# libFuzzer's coverage instrumentation: the libraries the fuzz targets link
# (cmake/JaiaAieFuzzInstrumentation.cmake, called from the root CMakeLists.txt).
# Unity builds (JAIA_AIE_UNITY_BUILD): the files of a library share the JSON, Eigen and filter
# headers and their instantiations, so batches compile in about 55 % of the compiler time of
# separate files, and one unit per library in less again (batch size 0: the log library's three
# batches of 8 took 23 s of compiler CPU, one unit 19 s; docs/testing.md, "CI duration").
set(CMAKE_UNITY_BUILD ${JAIA_AIE_UNITY_BUILD})
set(CMAKE_UNITY_BUILD_BATCH_SIZE 0)
add_subdirectory(common)    # errors, atomic files, number formatting, the CSV dialect, geodesy
add_subdirectory(config)    # JSON configuration (nlohmann-json)
add_subdirectory(log)       # log schema, reading, resampling, measurements
add_subdirectory(replay)    # replay pipeline, estimates column table, writer, evaluate
add_subdirectory(sim)       # vehicle simulator
add_subdirectory(identify)  # Ceres system identification
add_subdirectory(tune)      # settings from the log itself (NLopt)
