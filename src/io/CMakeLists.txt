# jaia_aie_io: filled in by its component.
add_library(jaia_aie_io INTERFACE)
