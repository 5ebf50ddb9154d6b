# jaia_aie_identify: filled in by its component.
add_library(jaia_aie_identify INTERFACE)
