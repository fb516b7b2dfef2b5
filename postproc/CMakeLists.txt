# chutepost: a library (readers, coarse-graining, outputs) and the program on top.
add_library(chutepost_core STATIC
  src/version.cpp
  src/io/byte_source.cpp
  src/io/text_frame.cpp
  src/io/atom_dump.cpp
  src/io/contact_dump.cpp
  src/io/dump_series.cpp
  src/io/run_meta.cpp
  src/io/profile_table.cpp
  src/io/bulk_series.cpp
  src/cg/phase.cpp
  src/cg/profile_sums.cpp
  src/cg/profile_fields.cpp
  src/cg/phase_derivative.cpp
  src/cg/balance.cpp
  src/cg/bulk.cpp
  src/cg/network.cpp
  src/cg/flowcurve.cpp
  src/cg/steady.cpp
  src/cg/block_stats.cpp
  src/cg/network_contacts.cpp
  src/out/network_segments.cpp
  src/out/csv_table.cpp
  src/out/atomic_file.cpp
  src/out/progress.cpp
  src/out/profile_csv.cpp
  src/out/bulk_csv.cpp
  src/out/vtk_writer.cpp
  src/app/inputs.cpp
  src/app/paired_frames.cpp
  src/app/cmd_info.cpp
  src/app/cmd_profiles.cpp
  src/app/frame_options.cpp
  src/app/cmd_balance.cpp
  src/app/cmd_network.cpp
  src/app/cmd_vtk.cpp
  src/app/cmd_flowcurve.cpp
  src/app/cmd_steady.cpp
)
# The master-curve defaults are the measured constants (docs/measured/master-curve.json,
# written by `make master-curve`), read here at configure time: no hand copy to drift.
set(MC_SOURCE docs/measured/master-curve.json)
set(MC_JSON_PATH ${PROJECT_SOURCE_DIR}/${MC_SOURCE})
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${MC_JSON_PATH})
file(READ ${MC_JSON_PATH} MC_JSON)
foreach(key phi_c a_qs a_int b)
  string(JSON MC_${key} ERROR_VARIABLE mc_error GET "${MC_JSON}" constants ${key})
  if(mc_error)
    message(FATAL_ERROR "${MC_JSON_PATH}: expected a number at constants.${key}: ${mc_error}")
  endif()
endforeach()
configure_file(src/cg/master_curve_constants.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/cg/master_curve_constants.hpp
               @ONLY)
target_include_directories(chutepost_core PUBLIC src ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(chutepost_core PUBLIC CLI11::CLI11 Eigen3::Eigen nlohmann_json::nlohmann_json
                                             ZLIB::ZLIB Threads::Threads ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS chutepost_core MODULES ${VTK_LIBRARIES})

add_executable(chutepost src/main.cpp)
target_link_libraries(chutepost PRIVATE chutepost_core)
