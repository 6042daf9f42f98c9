# Command-line tools over the simulation core. They do I/O, so they live beside
# sortie_core, never inside it.
add_subdirectory(sim)
