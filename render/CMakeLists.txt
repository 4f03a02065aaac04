# The renderer: Embree scene and shot assembly (prototype cache, brush geometry), fluid surfacing, camera, sampler, materials, lights, integrator, film, image I/O.
add_library(mstamp_render
    area_light.cpp
    base_geometry.cpp
    brush_geometry.cpp
    bsdf.cpp
    camera.cpp
    contact_sheet.cpp
    cryptomatte.cpp
    dielectric_bsdf.cpp
    display.cpp
    distribution.cpp
    embree_device.cpp
    embree_scene.cpp
    environment_light.cpp
    film.cpp
    image_diff.cpp
    image_io.cpp
    integrator.cpp
    material.cpp
    motion.cpp
    ocio_display.cpp
    prototype.cpp
    prototype_cache.cpp
    renderer.cpp
    sampler.cpp
    scene.cpp
    shot_frame.cpp
    sun_light.cpp
    surfacing.cpp
    texture.cpp
    turntable.cpp
)
target_include_directories(mstamp_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mstamp_render
    PUBLIC mstamp_core mstamp_stamps glm::glm
    PRIVATE mstamp_warnings embree TBB::tbb PkgConfig::OCIO ${CMAKE_DL_LIBS})

# Under UBSan, one third-party false positive: TBB's concurrent_hash_map iterator (inlined here
# through OpenVDB's point grids, whose trees register their accessors in one) casts its tagged
# sentinel pointers (0x3) to nodes, which the alignment check reports as each point index tree
# is destroyed. Only that check, only in this file; the rest of UBSan stays on.
if(MSTAMP_SANITIZE MATCHES "undefined")
    set_source_files_properties(surfacing_module.cpp PROPERTIES COMPILE_OPTIONS "-fno-sanitize=alignment")
endif()

# OpenImageIO as a module beside libmstamp_render.so, loaded on the first image read or write
# (render/image_backend.h): its ~260 libraries would otherwise load with every command.
add_library(mstamp_oiio MODULE oiio_image_io.cpp)
target_include_directories(mstamp_oiio PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(mstamp_oiio PRIVATE mstamp_core mstamp_warnings glm::glm PkgConfig::OIIO)
add_dependencies(mstamp_render mstamp_oiio)

# OpenVDB's level sets and meshing as a module beside libmstamp_render.so, loaded on the first
# surfacing (render/surfacing_backend.h): its relocations would otherwise cost every command.
add_library(mstamp_surfacing MODULE surfacing_module.cpp)
target_include_directories(mstamp_surfacing PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(mstamp_surfacing PRIVATE mstamp_core mstamp_warnings glm::glm TBB::tbb OpenVDB::openvdb)
add_dependencies(mstamp_render mstamp_surfacing)
