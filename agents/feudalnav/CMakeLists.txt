include(maps.cmake)
