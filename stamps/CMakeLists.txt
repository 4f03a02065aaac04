add_library(mstamp_stamps
    brush.cpp
    deform.cpp
    gltf_brush.cpp
    leaf_brush.cpp
    pose_cache.cpp
    spring_brush.cpp
    brush_catalog.cpp
    clip_playback.cpp
    noise.cpp
    lua_sandbox.cpp
    lua_math.cpp
    lua_cluster.cpp
    lua_stamp.cpp
    lua_shader.cpp
    lua_score.cpp
    stamp_engine.cpp
    stamps_io.cpp
    stamp_stats.cpp
)
target_include_directories(mstamp_stamps PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mstamp_stamps
    PUBLIC mstamp_core glm::glm
    PRIVATE mstamp_warnings TBB::tbb TBB::tbbmalloc nlohmann_json::nlohmann_json PkgConfig::LUA)
