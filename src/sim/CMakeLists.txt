# jaia_aie_sim: filled in by its component.
add_library(jaia_aie_sim INTERFACE)
