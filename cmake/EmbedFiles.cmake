# sortie_embed_files(<target> NAMESPACE <ns> FUNCTION <name> FILES <file>...)
#
# Compiles data files into a static library so that binaries never read model data
# relative to the current directory. The generated function returns a span of
# {name, text} pairs; the name is the file's base name, used in load errors.
# Editing a data file regenerates the source at the next build.

set(SORTIE_EMBED_SCRIPT "${CMAKE_CURRENT_LIST_DIR}/EmbedFilesScript.cmake")

function(sortie_embed_files target)
  cmake_parse_arguments(ARG "" "NAMESPACE;FUNCTION;HEADER" "FILES" ${ARGN})
  set(out_cc "${CMAKE_CURRENT_BINARY_DIR}/${target}.cc")
  add_custom_command(
    OUTPUT "${out_cc}"
    COMMAND "${CMAKE_COMMAND}" "-DOUTPUT=${out_cc}" "-DNAMESPACE=${ARG_NAMESPACE}"
            "-DFUNCTION=${ARG_FUNCTION}" "-DHEADER=${ARG_HEADER}" "-DFILES=${ARG_FILES}"
            -P "${SORTIE_EMBED_SCRIPT}"
    DEPENDS ${ARG_FILES} "${SORTIE_EMBED_SCRIPT}"
    COMMENT "Embedding ${target} data files"
    VERBATIM)
  add_library(${target} STATIC "${out_cc}")
  target_include_directories(${target} PRIVATE "${PROJECT_SOURCE_DIR}")
endfunction()
