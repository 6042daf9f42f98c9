cmake_minimum_required(VERSION 3.25)
project(Sortie VERSION 0.1.0 DESCRIPTION "Networked training range for fighter pilots" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 23)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(CompilerFlags)
include(Dependencies)
include(EmbedFiles)
include(SortieTesting)

# Every executable lands in one folder so tools and tests find each other.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")

enable_testing()

add_subdirectory(proto)
add_subdirectory(shared)
add_subdirectory(db)
add_subdirectory(server)
add_subdirectory(client)
add_subdirectory(tests)
