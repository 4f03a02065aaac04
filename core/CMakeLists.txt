add_library(mstamp_core
    atomic_file.cpp
    error.cpp
    frame.cpp
    frame_pattern.cpp
    frame_reader.cpp
    json_reader.cpp
    ply_io.cpp
    progress.cpp
    sequence.cpp
)
target_include_directories(mstamp_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mstamp_core
    PUBLIC glm::glm
    PUBLIC nlohmann_json::nlohmann_json
    PRIVATE mstamp_warnings TBB::tbb)
