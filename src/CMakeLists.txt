# Compiled parts. Each component owns its directory; the filter headers never link Ceres.
add_subdirectory(common)    # errors, atomic output files, number formatting
add_subdirectory(config)    # JSON configuration (nlohmann-json)
add_subdirectory(io)        # log reading, resampling, replay pipeline, writers
add_subdirectory(sim)       # vehicle simulator
add_subdirectory(identify)  # Ceres system identification
