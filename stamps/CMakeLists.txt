add_library(mstamp_stamps
    brush.cpp
    gltf_brush.cpp
    leaf_brush.cpp
    pose_cache.cpp
    spring_brush.cpp
)
target_include_directories(mstamp_stamps PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mstamp_stamps
    PUBLIC mstamp_core glm::glm
    PRIVATE mstamp_warnings)
