# The renderer: Embree scene, camera, sampler, materials, lights, integrator, film, image I/O.
add_library(mstamp_render
    area_light.cpp
    bsdf.cpp
    camera.cpp
    dielectric_bsdf.cpp
    distribution.cpp
    embree_device.cpp
    embree_scene.cpp
    environment_light.cpp
    film.cpp
    image_diff.cpp
    image_io.cpp
    integrator.cpp
    material.cpp
    renderer.cpp
    sampler.cpp
    scene.cpp
    sun_light.cpp
    texture.cpp
)
target_include_directories(mstamp_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mstamp_render
    PUBLIC mstamp_core glm::glm
    PRIVATE mstamp_warnings embree TBB::tbb PkgConfig::OIIO)
