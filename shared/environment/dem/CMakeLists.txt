# sortie_dem: digital elevation models read through GDAL and resampled onto a range's
# grid, and a range's description read from its TOML file. It does file I/O, so it lives
# beside sortie_core, never inside it; the server (and a station that renders the
# terrain) link it, the simulation step never does.
add_library(sortie_dem STATIC dem_loader.cc orthophoto.cc range_config_file.cc)
target_link_libraries(sortie_dem PUBLIC sortie_core tomlplusplus::tomlplusplus PRIVATE GDAL::GDAL)
