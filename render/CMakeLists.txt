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
    PRIVATE mstamp_warnings embree TBB::tbb PkgConfig::OIIO PkgConfig::OCIO OpenVDB::openvdb)
