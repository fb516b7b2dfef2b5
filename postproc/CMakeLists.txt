# chutepost: the library (readers, coarse-graining, outputs) and the program.
add_library(chutepost_core STATIC
  src/version.cpp
)
target_include_directories(chutepost_core PUBLIC src)
target_link_libraries(chutepost_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json ZLIB::ZLIB
                                             ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS chutepost_core MODULES ${VTK_LIBRARIES})

add_executable(chutepost src/main.cpp)
target_link_libraries(chutepost PRIVATE chutepost_core CLI11::CLI11)
