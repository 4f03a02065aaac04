add_library(mstamp_core
    atomic_file.cpp
    error.cpp
    frame.cpp
    frame_pattern.cpp
    frame_reader.cpp
    gltf_asset.cpp
    gltf_loader.cpp
    gltf_pose.cpp
    gltf_source.cpp
    gltf_writer.cpp
    mesh.cpp
    ply_io.cpp
    progress.cpp
    sequence.cpp
)
target_include_directories(mstamp_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mstamp_core
    PUBLIC glm::glm
    PRIVATE mstamp_warnings TBB::tbb nlohmann_json::nlohmann_json)
# tinygltf includes stb_image.h unqualified; only core/gltf_*.cpp include it.
target_include_directories(mstamp_core PRIVATE /usr/include/stb)
